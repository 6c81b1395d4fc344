// ---- line (infinite): rho = w / (c + d dist^2(x, line)) ----
// fog_line[3i] = (point', w / s), fog_line[3i + 1] = (unit direction, c / s), fog_line[3i + 2] = (d / s, 0, 0, 0),
// s = max(c, d) (see point)
uniform vec4 fog_line[{{vec4_count}}];

float fog_tau_line(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_line[3 * i];
    vec4 B = fog_line[3 * i + 1];
    return A.w * fog_line_form(o - A.xyz, u, B.xyz, 0.0, L, B.w, fog_line[3 * i + 2].x);
}

float fog_rho_line(int i, vec3 x) {
    vec4 A = fog_line[3 * i];
    vec4 B = fog_line[3 * i + 1];
    vec3 w = x - A.xyz;
    vec3 r = w - dot(w, B.xyz) * B.xyz;
    return A.w / (B.w + fog_line[3 * i + 2].x * dot(r, r));
}
