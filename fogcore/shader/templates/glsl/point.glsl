// ---- point: rho = w / (c + d |x - centre|^2) ----
// fog_point[2i] = (centre', w / s), fog_point[2i + 1] = (c / s, d / s, 0, 0), s = max(c, d): the forms are
// homogeneous in (w, c, d), and scaled their float32 r^2 stays below 1 + e (fogcore.families.potentials)
uniform vec4 fog_point[{{vec4_count}}];

float fog_tau_point(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_point[2 * i];
    vec4 B = fog_point[2 * i + 1];
    return A.w * fog_point_form(o - A.xyz, u, 0.0, L, B.x, B.y);
}

float fog_rho_point(int i, vec3 x) {
    vec4 A = fog_point[2 * i];
    vec4 B = fog_point[2 * i + 1];
    vec3 r = x - A.xyz;
    return A.w / (B.x + B.y * dot(r, r));
}
