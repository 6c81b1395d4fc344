// Final pass: C = f C_in + (1 - f) C_fog(u) per pixel (paper equation 5), then sRGB.
// Defines chosen by the renderer:
//   FOG_NONE | FOG_INLINE (closed form at this pixel: the "pixel" method) | FOG_TEXTURE (a fog texture)
//   FOG_BILATERAL      depth-aware upsampling of a low-resolution fog texture: guided by the inverse
//                      view depth (one bilinear fetch, see fog_sample), or with VIEW_OPTICAL_DEPTH the
//                      four-tap joint bilateral
//   FOG_ADAPTIVE       the adaptive method's first pass (fogcore.adaptive): u_fog is its lattice of
//                      (f, C_fog), FOG_LATTICE_SHIFT its step; every pixel takes both interpolated, then
//                      the refinement pass (this file with FOG_INLINE over adaptive_refine.vert) draws
//                      the refined cells again
//   FOG_FLAT_COLOR     the design has no in-scattering: C_fog is the uniform u_fog_rgb (skips
//                      fog_color's normalize and pow per pixel, a quarter of this pass on llvmpipe)
//   VIEW_FINAL | VIEW_TRANSMITTANCE | VIEW_OPTICAL_DEPTH | VIEW_DENSITY_SLICE | VIEW_SCENE

uniform sampler2D u_color;      // linear scene colour, full resolution; alpha: 1 / view depth (0: sky)
uniform sampler2D u_depth;      // window depth, full resolution
uniform sampler2D u_fog;        // fog_texel(..) at fog size (common.glsl)
uniform ivec2 u_fog_size;
uniform float u_sky_distance;   // < 0: null
uniform int u_slice_axis;       // 0 x, 1 y, 2 z
uniform float u_slice_offset;   // slice plane minus eye on that axis (taken in float64 on the CPU)
uniform float u_density_scale;  // extinction shown at the top of the ramp (1/length)
uniform float u_bilateral_sigma;// relative view-depth difference that halves a texel's weight
uniform vec3 u_fog_rgb;         // C_fog (linear) when FOG_FLAT_COLOR

out vec4 frag_color;

#ifdef FOG_TEXTURE
// Guided upsampling (final and transmittance views). The texel holds (f, f g, g, g^2), g = 1 / view
// depth, so one bilinear fetch gives the footprint's means of f, f g, g and g^2 (bilinear weights);
// f is fitted as a line in g over the footprint (the local linear model of a guided filter) and read
// at this pixel's g (the scene pass wrote it into the colour's alpha). Where the footprint straddles
// a silhouette between two surfaces (or a surface and the sky, g = 0) the line goes through both
// and gives each side its own f, no halo; where its depths agree (variance below the scale set by
// u_bilateral_sigma, a relative depth difference) the slope fades to 0 and this is plain bilinear.
// Branch-free, one fetch: on llvmpipe a texel fetch costs more than the arithmetic here.
float fog_sample_guided(vec2 xy, float g) {
    vec4 s = texture(u_fog, xy / vec2(u_image_size));
    float var = max(s.w - s.z * s.z, 0.0);
    float cov = s.y - s.x * s.z;
    float scale = u_bilateral_sigma * s.z;
    float slope = cov / (var + scale * scale + 1.0e-30);
    return clamp(s.x + slope * (g - s.z), 0.0, 1.0);
}

// Joint bilateral upsampling (optical-depth view, whose texels keep (f, tau, hit, view depth)): the
// 2x2 bilinear footprint, each texel weighted by how close its view depth is to this pixel's; if none
// is close (a thin object the texture missed), the texel of nearest depth.
vec2 fog_sample(ivec2 pix, bool hit, float z) {
    vec2 tc = (vec2(pix) + 0.5) * vec2(u_fog_size) / vec2(u_image_size) - 0.5;
#ifndef FOG_BILATERAL
    vec4 s = texture(u_fog, (tc + 0.5) / vec2(u_fog_size));
    return s.rg;
#else
    // The bilinear footprint's four texels (f, hit, view depth), weighted in vec4s: branch-free,
    // which is what a SIMD rasteriser like llvmpipe runs fastest.
    // Order: (i0, j1), (i1, j1), (i1, j0), (i0, j0).
    vec2 base = floor(tc);
    vec2 fr = tc - base;
    ivec2 c0 = clamp(ivec2(base), ivec2(0), u_fog_size - 1);
    ivec2 c1 = clamp(ivec2(base) + 1, ivec2(0), u_fog_size - 1);
    vec4 t0 = texelFetch(u_fog, ivec2(c0.x, c1.y), 0), t1 = texelFetch(u_fog, c1, 0);
    vec4 t2 = texelFetch(u_fog, ivec2(c1.x, c0.y), 0), t3 = texelFetch(u_fog, c0, 0);
    vec4 F = vec4(t0.r, t1.r, t2.r, t3.r), H = vec4(t0.b, t1.b, t2.b, t3.b), Z = vec4(t0.a, t1.a, t2.a, t3.a);
    vec4 wb = vec4((1.0 - fr.x) * fr.y, fr.x * fr.y, fr.x * (1.0 - fr.y), (1.0 - fr.x) * (1.0 - fr.y));
    vec4 texel_hit = step(0.5, H);
    vec4 same = hit ? texel_hit : 1.0 - texel_hit;             // 1 where texel and pixel agree on hit/sky
    vec4 diff = hit ? abs(Z - z) / max(z, 1.0e-6) : vec4(0.0);
    diff = mix(vec4(1.0e3), diff, same);
    vec4 r = diff / u_bilateral_sigma;
    vec4 r2 = r * r;
    vec4 w = wb / (1.0 + r2 * r2);
    float wsum = dot(w, vec4(1.0));
    // nearest depth: the texel of smallest diff
    float m = min(min(diff.x, diff.y), min(diff.z, diff.w));
    vec4 pick = step(diff, vec4(m));
    pick /= dot(pick, vec4(1.0));
    vec4 weights = wsum > 1.0e-3 ? w / wsum : pick;
    float f = dot(weights, F);
    float tau = dot(weights, vec4(t0.g, t1.g, t2.g, t3.g));
    return vec2(f, tau);
#endif
}
#endif

#ifdef FOG_ADAPTIVE
// (f, C_fog) of the pixel: the bilinear interpolation of the lattice (u_fog) between the four nodes
// around it, node i at pixel i 2^shift, weights (x - node) / 2^shift. Four unfiltered fetches and the
// weights here: on llvmpipe a filtered fetch of a float texture costs more. The refined cells are
// drawn over by the refinement pass (fogcore.adaptive).
vec4 fog_adaptive(ivec2 pix) {
    ivec2 i0 = pix >> FOG_LATTICE_SHIFT;
    ivec2 i1 = i0 + 1;
    vec2 t = vec2(pix - (i0 << FOG_LATTICE_SHIFT)) * (1.0 / float(1 << FOG_LATTICE_SHIFT));
    vec4 bottom = mix(texelFetch(u_fog, i0, 0), texelFetch(u_fog, ivec2(i1.x, i0.y), 0), t.x);
    vec4 top = mix(texelFetch(u_fog, ivec2(i0.x, i1.y), 0), texelFetch(u_fog, i1, 0), t.x);
    return mix(bottom, top, t.y);
}
#endif

void main() {
    ivec2 pix = ivec2(gl_FragCoord.xy);
    vec4 scene = texelFetch(u_color, pix, 0);
    vec3 c_in = scene.rgb;
    // (each input below is read only by the defines that use it; the compiler drops the rest)
    float d = texelFetch(u_depth, pix, 0).r;
    bool hit = d < 1.0;
    float z = hit ? linear_view_depth(d) : 1.0e30;
    vec3 ray = window_ray(gl_FragCoord.xy);

    float f = 1.0;
    float tau = 0.0;
#if defined(FOG_INLINE)
    float rr = dot(ray, ray);
    float inv = inversesqrt(rr);
    vec3 u = ray * inv;                         // unit view direction; |p| = z |ray|
    f = FOG_EVAL_RAY(u, z * rr * inv, hit);
#ifdef VIEW_OPTICAL_DEPTH
    vec3 p = hit ? ray * z : sky_offset(ray);   // relative to the eye
    if (hit) tau = fog_optical_depth(vec3(0.0), p);
    else tau = u_sky_distance < 0.0 ? 1.0e30 : fog_optical_depth(vec3(0.0), u * u_sky_distance);
#endif
#elif defined(FOG_ADAPTIVE)
    vec4 lattice = fog_adaptive(pix);
    f = lattice.x;
#elif defined(FOG_TEXTURE) && defined(FOG_BILATERAL) && !defined(VIEW_OPTICAL_DEPTH)
    f = fog_sample_guided(gl_FragCoord.xy, scene.a);
#elif defined(FOG_TEXTURE)
    vec2 ft = fog_sample(pix, hit, z);
    f = ft.x;
    tau = ft.y;
#endif
#ifndef FOG_INLINE
    float inv = inversesqrt(dot(ray, ray));
    vec3 u = ray * inv;                         // (only fog_color_cos below uses it: dot(ray, sun) * inv)
#endif

    vec3 rgb;
#if defined(VIEW_TRANSMITTANCE)
    frag_color = vec4(vec3(clamp(f, 0.0, 1.0)), 1.0);  // grey level = f, not sRGB-encoded
    return;
#elif defined(VIEW_OPTICAL_DEPTH)
    float x = max(tau, 0.0);
    frag_color = vec4(false_colour(x / (1.0 + x)), 1.0);  // tau = 1 at mid-ramp, infinite at the top
    return;
#elif defined(VIEW_DENSITY_SLICE)
    rgb = linear_to_srgb(c_in);
    float ra = ray[u_slice_axis];
    float tz = abs(ra) > 1.0e-12 ? u_slice_offset / ra : -1.0;
    if (tz > u_near_far.x && tz < z) {
        float k = fog_density(ray * tz);   // eye-relative
        float level = k / u_density_scale;
        vec3 colour = k >= 0.0 ? false_colour(level) : mix(vec3(0.35, 0.0, 0.0), vec3(1.0, 0.3, 0.2), clamp(-level, 0.0, 1.0));
        float lv = abs(level) * 10.0;
        float iso = abs(fract(lv + 0.5) - 0.5) / max(fwidth(lv), 1.0e-6);
        colour *= mix(0.55, 1.0, clamp(iso, 0.0, 1.0));   // iso-lines every tenth of the scale
        rgb = mix(rgb, colour, 0.85);
    }
    frag_color = vec4(rgb, 1.0);
    return;
#else
#if !defined(FOG_NONE) && !defined(VIEW_SCENE)
#if defined(FOG_FLAT_COLOR)
    rgb = f * c_in + (1.0 - f) * u_fog_rgb;
#elif defined(FOG_ADAPTIVE)
    rgb = f * c_in + (1.0 - f) * lattice.yzw;     // C_fog interpolated with f (no pow per pixel)
#else
    rgb = f * c_in + (1.0 - f) * fog_color_cos(dot(ray, fog_sun) * inv);   // u . sun, u unit
#endif
#else
    rgb = c_in;
#endif
    frag_color = vec4(linear_to_srgb(rgb), 1.0);
#endif
}
