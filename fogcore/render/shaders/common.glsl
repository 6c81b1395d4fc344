// Shared helpers of the renderer's passes: colour transfer, depth and ray reconstruction.
// Uniforms are set once per frame by fogcore/render/renderer.py (nothing here depends on the pixel).

uniform vec3 u_eye;              // camera position, world
uniform mat3 u_cam_to_world;     // rotation part of the inverse view matrix
uniform vec4 u_proj;             // (P[0][0], P[1][1], P[0][2], P[1][2]) of the perspective projection
uniform vec2 u_near_far;         // near, far (scene units)
uniform ivec2 u_image_size;      // full-resolution image, pixels
uniform vec3 u_ray0;             // view_ray(pixel_ndc(.)) as an affine function of the window position
uniform vec3 u_ray_dx;           // (gl_FragCoord.xy, a pixel centre): u_ray0 + x u_ray_dx + y u_ray_dy,
uniform vec3 u_ray_dy;           // composed on the CPU in float64 once per frame (no divisions per pixel)

vec3 linear_to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

// Window depth in [0, 1] -> distance along the view axis. Written as
// n f / (f (1 - d) + n d), which keeps float32 accuracy for d near 1
// (the textbook form through the inverse projection cancels there).
float linear_view_depth(float d) {
    float n = u_near_far.x, f = u_near_far.y;
    return n * f / (f * (1.0 - d) + n * d);
}

// NDC of the centre of a full-resolution pixel (GL convention: y up, row 0 at the bottom).
vec2 pixel_ndc(ivec2 pixel) {
    return (vec2(pixel) + 0.5) / vec2(u_image_size) * 2.0 - 1.0;
}

// World-space ray through an NDC position, scaled so that its view-axis component is 1:
// the point at view depth z is u_eye + view_ray(ndc) * z. This is the inverse view-projection
// applied in two exact steps (inverse projection of a direction, then the camera rotation).
vec3 view_ray(vec2 ndc) {
    vec3 d = vec3((ndc.x + u_proj.z) / u_proj.x, (ndc.y + u_proj.w) / u_proj.y, -1.0);
    return u_cam_to_world * d;
}

// Integer division n / m for 0 <= n < 2^31, 0 < m < 2^16, given inv_m = 1 / m as a float: a float
// estimate corrected by one integer remainder step (exact; llvmpipe has no vector integer divide and
// splits an ivec2 division into scalar ones, a tenth of a small fog pass).
ivec2 div_exact(ivec2 n, ivec2 m, vec2 inv_m) {
    ivec2 q = ivec2(vec2(n) * inv_m);
    ivec2 r = n - q * m;
    q += ivec2(greaterThanEqual(r, m)) - ivec2(lessThan(r, ivec2(0)));
    return q;
}

// The same ray at window position xy (pixel centres are at + 0.5): two multiply-adds, no division.
vec3 window_ray(vec2 xy) {
    return u_ray0 + xy.x * u_ray_dx + xy.y * u_ray_dy;
}

// The fog texture's texel for the final and transmittance views: (f, f g, g, g^2) with g the inverse
// view depth (0 for the sky, also for an aa texel less than half covered). One bilinear fetch then
// gives the footprint's weighted means of f, g, f g and g^2, all the guided upsampling in
// composite.frag needs. The optical-depth view keeps (f, tau, hit fraction, view depth) and the
// four-tap bilateral. (The adaptive method's lattice holds (f, C_fog): fog_texture.frag.)
vec4 fog_texel(float f, float tau, float coverage, float z) {
#ifdef VIEW_OPTICAL_DEPTH
    return vec4(f, tau, coverage, z);
#else
    float g = coverage >= 0.5 ? 1.0 / z : 0.0;
    return vec4(f, f * g, g, g * g);
#endif
}

// The fog library is given eye-relative positions (its uniforms are set with origin = eye):
// the eye is vec3(0) and a seen point is view_ray(ndc) * z, small numbers even far from the
// world origin. A pixel that hit nothing (the sky) passes a point along its ray:
// fog_transmittance(.., false) only uses its direction.
vec3 sky_offset(vec3 ray) {
    return normalize(ray) * u_near_far.y;
}

// A perceptual false-colour ramp (viridis, polynomial fit), x in [0, 1].
vec3 false_colour(float x) {
    x = clamp(x, 0.0, 1.0);
    const vec3 c0 = vec3(0.2777273272234177, 0.005407344544966578, 0.3340998053353061);
    const vec3 c1 = vec3(0.1050930431085774, 1.404613529898575, 1.384590162594685);
    const vec3 c2 = vec3(-0.3308618287255563, 0.214847559468213, 0.09509516302823659);
    const vec3 c3 = vec3(-4.634230498983486, -5.799100973351585, -19.33244095627987);
    const vec3 c4 = vec3(6.228269936347081, 14.17993336680509, 56.69055260068105);
    const vec3 c5 = vec3(4.776384997670288, -13.74514537774601, -65.35303263337234);
    const vec3 c6 = vec3(-5.435455855934631, 4.645852612178535, 26.3124352495832);
    return c0 + x * (c1 + x * (c2 + x * (c3 + x * (c4 + x * (c5 + x * c6)))));
}
