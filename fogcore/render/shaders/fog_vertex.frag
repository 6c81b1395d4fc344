// The buffer method's fog texture: interpolated per-vertex f where geometry is, the sky's
// per-texel f (drawn first by fog_sky.frag) elsewhere.
in float v_f;
in float v_tau;
in vec3 v_world;
in vec3 v_rel;

layout(location = 0) out vec4 out_fog;
#ifdef FOG_WRITE_WORLD
layout(location = 1) out vec4 out_world;
#endif

void main() {
    float z = dot(v_rel, -u_cam_to_world[2]);
    out_fog = fog_texel(v_f, v_tau, 1.0, z);
    #ifdef FOG_WRITE_WORLD
    out_world = vec4(v_world, 1.0);
    #endif
}
