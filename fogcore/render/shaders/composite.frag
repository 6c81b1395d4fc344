// Final pass: C = f C_in + (1 - f) C_fog(u) per pixel (paper equation 5), then sRGB.
// Defines chosen by the renderer:
//   FOG_NONE | FOG_INLINE (closed form at this pixel: the "pixel" method) | FOG_TEXTURE (a fog texture)
//   FOG_BILATERAL      depth-aware upsampling of a low-resolution fog texture
//   VIEW_FINAL | VIEW_TRANSMITTANCE | VIEW_OPTICAL_DEPTH | VIEW_DENSITY_SLICE | VIEW_SCENE

uniform sampler2D u_color;      // linear scene colour, full resolution
uniform sampler2D u_depth;      // window depth, full resolution
uniform sampler2D u_fog;        // (f, optical depth, hit fraction, view depth) at fog size
uniform ivec2 u_fog_size;
uniform float u_sky_distance;   // < 0: null
uniform int u_slice_axis;       // 0 x, 1 y, 2 z
uniform float u_slice_value;
uniform float u_density_scale;  // extinction shown at the top of the ramp (1/length)
uniform float u_bilateral_sigma;// relative view-depth difference that halves a texel's weight

out vec4 frag_color;

#ifdef FOG_TEXTURE
// Joint bilateral upsampling: the 2x2 bilinear footprint, each texel weighted by how close its
// view depth is to this pixel's; if none is close (a thin object the texture missed), the texel
// of nearest depth.
vec2 fog_sample(ivec2 pix, bool hit, float z) {
    vec2 tc = (vec2(pix) + 0.5) * vec2(u_fog_size) / vec2(u_image_size) - 0.5;
#ifndef FOG_BILATERAL
    vec4 s = texture(u_fog, (tc + 0.5) / vec2(u_fog_size));
    return s.rg;
#else
    ivec2 i0 = ivec2(floor(tc));
    vec2 fr = tc - vec2(i0);
    vec2 acc = vec2(0.0);
    float wsum = 0.0;
    float best = 1.0e30;
    vec2 nearest = vec2(0.0);
    for (int k = 0; k < 4; ++k) {
        ivec2 off = ivec2(k & 1, k >> 1);
        ivec2 c = clamp(i0 + off, ivec2(0), u_fog_size - 1);
        vec4 s = texelFetch(u_fog, c, 0);
        float wb = (off.x == 1 ? fr.x : 1.0 - fr.x) * (off.y == 1 ? fr.y : 1.0 - fr.y);
        bool texel_hit = s.b > 0.5;
        float diff = hit ? (texel_hit ? abs(s.a - z) / max(z, 1.0e-6) : 1.0e3)
                         : (texel_hit ? 1.0e3 : 0.0);
        float r = diff / u_bilateral_sigma;
        float w = wb / (1.0 + r * r * r * r);
        acc += w * s.rg;
        wsum += w;
        if (diff < best) { best = diff; nearest = s.rg; }
    }
    return wsum > 1.0e-3 ? acc / wsum : nearest;
#endif
}
#endif

void main() {
    ivec2 pix = ivec2(gl_FragCoord.xy);
    vec3 c_in = texelFetch(u_color, pix, 0).rgb;
    float d = texelFetch(u_depth, pix, 0).r;
    bool hit = d < 1.0;
    float z = hit ? linear_view_depth(d) : 1.0e30;
    vec3 ray = view_ray(pixel_ndc(pix));
    vec3 u = normalize(ray);

    float f = 1.0;
    float tau = 0.0;
#if defined(FOG_INLINE)
    vec3 p = hit ? ray * z : sky_offset(ray);   // relative to the eye
    f = FOG_EVAL(vec3(0.0), p, hit);
#ifdef VIEW_OPTICAL_DEPTH
    if (hit) tau = fog_optical_depth(vec3(0.0), p);
    else tau = u_sky_distance < 0.0 ? 1.0e30 : fog_optical_depth(vec3(0.0), u * u_sky_distance);
#endif
#elif defined(FOG_TEXTURE)
    vec2 ft = fog_sample(pix, hit, z);
    f = ft.x;
    tau = ft.y;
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
    float tz = abs(ra) > 1.0e-12 ? (u_slice_value - u_eye[u_slice_axis]) / ra : -1.0;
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
    rgb = f * c_in + (1.0 - f) * fog_color(u);
#else
    rgb = c_in;
#endif
    frag_color = vec4(linear_to_srgb(rgb), 1.0);
#endif
}
