// The buffer method's background: the sky's f per fog texel, drawn after the geometry at the far
// plane (depth test <=), so it lands only where no geometry was drawn.
uniform ivec2 u_fog_size;
uniform vec2 u_inv_twice_fog_size;   // 1 / (2 fog size), for div_exact
#ifdef VIEW_OPTICAL_DEPTH
uniform float u_sky_distance;   // < 0: null (the sky is fully fogged)
#endif

layout(location = 0) out vec4 out_fog;
#ifdef FOG_WRITE_WORLD
layout(location = 1) out vec4 out_world;
#endif

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy);
    ivec2 centre = min(div_exact((2 * texel + 1) * u_image_size, 2 * u_fog_size, u_inv_twice_fog_size),
                       u_image_size - 1);
    vec3 ray = window_ray(vec2(centre) + 0.5);
    float tau = 0.0;
#ifdef VIEW_OPTICAL_DEPTH
    // as fog_texture.frag's eval_tau: the sky lies at sky_distance along the ray, or is infinitely far
    tau = u_sky_distance < 0.0 ? 1.0e30 : fog_optical_depth(vec3(0.0), normalize(ray) * u_sky_distance);
#endif
    out_fog = fog_texel(FOG_EVAL(vec3(0.0), sky_offset(ray), false), tau, 0.0, 1.0e30);
    #ifdef FOG_WRITE_WORLD
    out_world = vec4(0.0);
    #endif
    gl_FragDepth = 1.0;
}
