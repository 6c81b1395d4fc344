// Scene pass: base colour lit by a directional sun and a high ambient (the paper's daylight),
// linear RGB out; sRGB is applied once, on the final blit. Alpha: 1 / view depth (gl_FragCoord.w is
// 1 / w_clip, and w_clip is the view depth for a perspective projection), the guide of the composite's
// upsampling of the fog texture; the clear leaves 0 there (the sky).
in vec3 v_normal;
in vec4 v_color;
in vec2 v_uv;

uniform bool u_has_texture;
uniform sampler2D u_texture;     // base colour, an sRGB texture (GL_SRGB8_ALPHA8: sampled as linear)
uniform vec3 u_sun_dir;          // unit, towards the sun
uniform vec3 u_sun_color;        // linear, intensity included
uniform vec3 u_ambient;          // linear

out vec4 frag_color;

void main() {
    vec4 base = v_color;             // linear, the material's base colour factor included
    if (u_has_texture) base *= texture(u_texture, v_uv);
    vec3 n = normalize(v_normal);
    float ndl = max(dot(n, u_sun_dir), 0.0);
    frag_color = vec4(base.rgb * (u_ambient + u_sun_color * ndl), gl_FragCoord.w);
}
