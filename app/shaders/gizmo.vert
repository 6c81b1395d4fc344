// Gizmo lines and points (app/overlays.py): world position and colour per vertex.
#version 330
uniform mat4 mvp;
uniform float point_size;
in vec3 in_pos;
in vec4 in_color;
out vec4 v_color;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    gl_PointSize = point_size;
    v_color = in_color;
}
