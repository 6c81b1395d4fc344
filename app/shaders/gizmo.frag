// Gizmos depth-tested against the scene's depth map: occluded parts dimmed (app/overlays.py).
#version 330
uniform sampler2D u_scene_depth;  // the scene's window depth (any size: sampled by the pixel's place)
uniform vec2 u_target_size;       // the framebuffer the gizmos are drawn into, in pixels
uniform vec2 u_near_far;
uniform float u_hidden_alpha;     // alpha factor where the scene is in front of the gizmo
uniform bool u_round;             // points: round handles with a dark rim
in vec4 v_color;
out vec4 f_color;

float linear_depth(float d) {
    float n = u_near_far.x, f = u_near_far.y;
    return 2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n));
}

void main() {
    vec4 c = v_color;
    if (u_round) {
        float r = length(gl_PointCoord - vec2(0.5)) * 2.0;
        if (r > 1.0) discard;
        if (r > 0.72) c.rgb *= 0.25;
    }
    float scene = texture(u_scene_depth, gl_FragCoord.xy / u_target_size).r;
    if (scene < 1.0) {
        float zs = linear_depth(scene), zg = linear_depth(gl_FragCoord.z);
        if (zg > zs * 1.004 + 0.03) c.a *= u_hidden_alpha;
    }
    f_color = c;
}
