// Scene pass: world-space meshes (the loader flattened node transforms), uploaded relative to the
// scene pass's origin (ScenePass.origin).
in vec3 in_position;
in vec3 in_normal;
in vec4 in_color;
in vec2 in_uv;

uniform mat4 u_view_proj;    // for in_position (the world's view-projection times the origin's translation)
uniform vec3 u_mesh_to_eye;  // origin - eye, a float64 difference: in_position + it is eye-relative

out vec3 v_normal;
out vec4 v_color;
out vec2 v_uv;
out vec3 v_rel;    // eye-relative position, small near the eye (the fragment's face normal is precise there)

void main() {
    v_normal = in_normal;
    v_color = in_color;
    v_uv = in_uv;
    v_rel = in_position + u_mesh_to_eye;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
