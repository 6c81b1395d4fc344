// Fog pass (the paper's depth-texture method, section 4.2): one fragment per fog texel.
// Recover the depth of the pixel the texel stands for, unproject it to the world point P and
// integrate the design from the eye to P in closed form (FOG_EVAL, chosen by the renderer:
// fog_transmittance or fog_march_transmittance). With FOG_AA the depth map is first averaged
// down to the texel (section 4.3): the world points of the covered pixels are averaged.
//
// Texel (i, j) of an (fw, fh) texture stands for the pixel ((2i + 1) W / (2 fw), (2j + 1) H / (2 fh))
// (integer division: the pixel under the texel's centre); GL orientation, row 0 at the bottom.
// With FOG_LATTICE_SHIFT (the adaptive method) texel i is the lattice node at pixel position i 2^shift:
// its ray, the depth of pixel min(i 2^shift, W - 1) (the last node may lie beyond the image's edge),
// and it holds (f, C_fog(ray)) (fogcore.adaptive).
// fogcore.reference does exactly the same on the CPU.

uniform sampler2D u_depth;       // full-resolution window depth
uniform ivec2 u_fog_size;
uniform vec2 u_inv_twice_fog_size;   // 1 / (2 fog size), for div_exact
uniform float u_sky_distance;   // < 0: null (the sky is fully fogged)

layout(location = 0) out vec4 out_fog;    // fog_texel(f, optical depth, hit fraction, view depth) (common.glsl)
#ifdef FOG_WRITE_WORLD  // only for read_aux
layout(location = 1) out vec4 out_world;  // world point, 1 where something was hit (else 0)
#endif

ivec2 texel_pixel(ivec2 texel) {
#ifdef FOG_LATTICE_SHIFT   // the adaptive method's lattice: every 2^shift-th pixel, edge to edge (fogcore.adaptive)
    return min(texel << FOG_LATTICE_SHIFT, u_image_size - 1);
#endif
    return min(div_exact((2 * texel + 1) * u_image_size, 2 * u_fog_size, u_inv_twice_fog_size), u_image_size - 1);
}

// p: the seen point relative to the eye
float eval_f(vec3 p, bool hit) {
    return FOG_EVAL(vec3(0.0), p, hit);
}

float eval_tau(vec3 p, bool hit) {
#ifdef VIEW_OPTICAL_DEPTH
    if (!hit) {
        if (u_sky_distance < 0.0) return 1.0e30;
        p = normalize(p) * u_sky_distance;
    }
    return fog_optical_depth(vec3(0.0), p);
#else
    return 0.0;
#endif
}

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy);
    ivec2 centre = texel_pixel(texel);
#ifdef FOG_LATTICE_SHIFT   // the ray of the lattice position itself (beyond the image for the last node)
    vec3 ray = window_ray(vec2(texel << FOG_LATTICE_SHIFT) + 0.5);
#else
    vec3 ray = window_ray(vec2(centre) + 0.5);
#endif
#ifdef FOG_AA
    ivec2 lo = (texel * u_image_size) / u_fog_size;
    ivec2 hi = min(((texel + 1) * u_image_size) / u_fog_size, u_image_size - 1);
    vec3 sum = vec3(0.0);
    int hits = 0;
    int total = 0;
    for (int y = lo.y; y <= hi.y; ++y) {
        // pixel centre inside the texel: 2 j H <= (2 y + 1) fh < 2 (j + 1) H
        int cy = (2 * y + 1) * u_fog_size.y;
        if (cy < 2 * texel.y * u_image_size.y || cy >= 2 * (texel.y + 1) * u_image_size.y) continue;
        for (int x = lo.x; x <= hi.x; ++x) {
            int cx = (2 * x + 1) * u_fog_size.x;
            if (cx < 2 * texel.x * u_image_size.x || cx >= 2 * (texel.x + 1) * u_image_size.x) continue;
            float d = texelFetch(u_depth, ivec2(x, y), 0).r;
            total += 1;
            if (d < 1.0) {
                hits += 1;
                sum += window_ray(vec2(x, y) + 0.5) * linear_view_depth(d);
            }
        }
    }
    if (total == 0) {  // texture finer than the image: the pixel under the centre
        float d = texelFetch(u_depth, centre, 0).r;
        total = 1;
        if (d < 1.0) { hits = 1; sum = ray * linear_view_depth(d); }
    }
    float coverage = float(hits) / float(total);
    vec3 p = sum / float(max(hits, 1));
    vec3 ps = sky_offset(ray);
    float f = 0.0;
    float tau = 0.0;
    if (hits > 0) { f += coverage * eval_f(p, true); tau += coverage * eval_tau(p, true); }
    if (hits < total) { f += (1.0 - coverage) * eval_f(ps, false); tau += (1.0 - coverage) * eval_tau(ps, false); }
    float z = hits > 0 ? dot(sum / float(hits), -u_cam_to_world[2]) : 1.0e30;
    out_fog = fog_texel(f, tau, coverage, z);
    #ifdef FOG_WRITE_WORLD
    out_world = vec4(hits > 0 ? u_eye + p : vec3(0.0), hits > 0 ? 1.0 : 0.0);
    #endif
#else
    float d = texelFetch(u_depth, centre, 0).r;
    bool hit = d < 1.0;
    float z = hit ? linear_view_depth(d) : 1.0e30;
    vec3 p = hit ? ray * z : sky_offset(ray);
    float rr = dot(ray, ray);
    float inv = inversesqrt(rr);            // u = ray / |ray|, |p| = z |ray|: no length, no division
    float f = FOG_EVAL_RAY(ray * inv, z * rr * inv, hit);
#ifdef FOG_LATTICE_SHIFT
    out_fog = vec4(f, fog_color(ray));     // (f, C_fog): the composite interpolates both in one tap
#else
    out_fog = fog_texel(f, eval_tau(p, hit), hit ? 1.0 : 0.0, z);
#endif
    #ifdef FOG_WRITE_WORLD
    out_world = vec4(hit ? u_eye + p : vec3(0.0), hit ? 1.0 : 0.0);
    #endif
#endif
}
