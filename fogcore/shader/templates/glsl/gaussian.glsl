// ---- gaussian: rho = w exp(-|x - centre|^2 / (2 sigma^2)) ----
// fog_gaussian[2i]     = (centre', w), centre' = centre + wind shift - origin
// fog_gaussian[2i + 1] = (1 / (sigma sqrt 2), sigma sqrt 2, 0, 0)
uniform vec4 fog_gaussian[{{vec4_count}}];

float fog_tau_gaussian(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_gaussian[2 * i];
    vec4 B = fog_gaussian[2 * i + 1];
    vec3 q = o - A.xyz;
    float g0 = dot(q, u);
    vec3 perp = q - g0 * u;
    float hp = dot(perp, perp) * B.x * B.x;
    return A.w * B.y * fog_gauss_integral(g0 * B.x, L * B.x, hp);
}

float fog_rho_gaussian(int i, vec3 x) {
    vec4 A = fog_gaussian[2 * i];
    vec3 r = (x - A.xyz) * fog_gaussian[2 * i + 1].x;
    return A.w * exp(-dot(r, r));
}
