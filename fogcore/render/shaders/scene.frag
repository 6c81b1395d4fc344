// Scene pass: base colour lit by a directional sun and a high ambient (the paper's daylight),
// linear RGB out; sRGB is applied once, on the final blit. Alpha: 1 / view depth (gl_FragCoord.w is
// 1 / w_clip, and w_clip is the view depth for a perspective projection), the guide of the composite's
// upsampling of the fog texture; the clear leaves 0 there (the sky).
//
// Two-sided, as the Mitsuba (twosided diffuse) and Cycles exports shade a mesh: a face is lit on the
// side the eye sees. The normal is turned round where it points to the other side of the triangle
// than the eye, judged by the triangle itself (its plane, from the screen derivatives of the
// eye-relative position), not by its winding: a file's normals then count whichever way its faces
// are wound. A normal within FACING_SLACK (cosine) of lying in the face's plane is kept as it is,
// so a normal bent along its face (a foliage card's, pointing up) does not flip pixel by pixel.
in vec3 v_normal;
in vec4 v_color;
in vec2 v_uv;
in vec3 v_rel;

uniform bool u_has_texture;
uniform sampler2D u_texture;     // base colour, an sRGB texture (GL_SRGB8_ALPHA8: sampled as linear)
uniform vec3 u_sun_dir;          // unit, towards the sun
uniform vec3 u_sun_color;        // linear, intensity included
uniform vec3 u_ambient;          // linear

out vec4 frag_color;

const float FACING_SLACK = 0.1;

// The triangle's unit normal on the eye's side; (0, 0, 0) where the derivatives give no plane.
vec3 face_towards_eye() {
    vec3 face = cross(dFdx(v_rel), dFdy(v_rel));
    float size = max(max(abs(face.x), abs(face.y)), abs(face.z));
    if (!(size > 0.0)) return vec3(0.0);
    face /= size;                    // first to about 1: a scene 1e-7 across would underflow the length
    face = normalize(face);
    return dot(face, v_rel) > 0.0 ? -face : face;
}

void main() {
    vec4 base = v_color;             // linear, the material's base colour factor included
    if (u_has_texture) base *= texture(u_texture, v_uv);
    vec3 n = normalize(v_normal);
    if (dot(n, face_towards_eye()) < -FACING_SLACK) n = -n;
    float ndl = max(dot(n, u_sun_dir), 0.0);
    frag_color = vec4(base.rgb * (u_ambient + u_sun_color * ndl), gl_FragCoord.w);
}
