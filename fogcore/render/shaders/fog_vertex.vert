// The paper's buffer method (section 4.3): f per vertex, interpolated by the rasteriser.
in vec3 in_position;     // relative to the scene pass's origin (ScenePass.origin)

uniform mat4 u_view_proj;    // for in_position (the world's view-projection times the origin's translation)
uniform vec3 u_mesh_to_eye;  // origin - eye, a float64 difference: in_position + it is eye-relative
uniform vec3 u_mesh_origin;  // the origin itself, for the world point of the aux buffers

out float v_f;
out float v_tau;   // optical depth to the vertex (only the optical-depth view reads it)
out vec3 v_world;
out vec3 v_rel;    // eye-relative position

void main() {
    vec3 rel = in_position + u_mesh_to_eye;
    v_f = FOG_EVAL(vec3(0.0), rel, true);   // eye-relative
#ifdef VIEW_OPTICAL_DEPTH
    v_tau = fog_optical_depth(vec3(0.0), rel);
#else
    v_tau = 0.0;
#endif
    v_world = in_position + u_mesh_origin;
    v_rel = rel;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
