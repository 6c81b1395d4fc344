// ---- cosine: rho = w cos(k (a . x) + phase) ----
// fog_cosine[2i]     = (k a, phase'), phase' = phase + k a . (origin - wind shift), reduced mod 2 pi in float64
// fog_cosine[2i + 1] = (w, 0, 0, 0)
uniform vec4 fog_cosine[{{vec4_count}}];

// Mid-point form L cos(k (a . M) + phase) sinc(k (a . u) L / 2), M = (O + P) / 2 (integrals.projections, the cosine).
float fog_tau_cosine(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_cosine[2 * i];
    float arg = dot(A.xyz, 0.5 * (o + p)) + A.w;
    float half_angle = 0.5 * dot(A.xyz, p - o);
    return fog_cosine[2 * i + 1].x * L * cos(arg) * fog_sinc(half_angle);
}

float fog_rho_cosine(int i, vec3 x) {
    vec4 A = fog_cosine[2 * i];
    return fog_cosine[2 * i + 1].x * cos(dot(A.xyz, x) + A.w);
}
