// The paper's buffer method (section 4.3): f per vertex, interpolated by the rasteriser.
in vec3 in_position;

uniform mat4 u_view_proj;

out float v_f;
out float v_tau;   // optical depth to the vertex (only the optical-depth view reads it)
out vec3 v_world;

void main() {
    v_f = FOG_EVAL(vec3(0.0), in_position - u_eye, true);   // eye-relative
#ifdef VIEW_OPTICAL_DEPTH
    v_tau = fog_optical_depth(vec3(0.0), in_position - u_eye);
#else
    v_tau = 0.0;
#endif
    v_world = in_position;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
