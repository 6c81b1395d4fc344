// Scene pass: world-space meshes (the loader flattened node transforms).
in vec3 in_position;
in vec3 in_normal;
in vec4 in_color;
in vec2 in_uv;

uniform mat4 u_view_proj;

out vec3 v_normal;
out vec4 v_color;
out vec2 v_uv;

void main() {
    v_normal = in_normal;
    v_color = in_color;
    v_uv = in_uv;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
