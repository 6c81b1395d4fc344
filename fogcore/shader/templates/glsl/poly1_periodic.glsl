// Whole periods counted: first partial tile + whole tiles * mean + last partial tile
// (integrals.polynomial); no loop, no bound.
float fog_tau_poly{{id}}(vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_poly[{{h}}];
    float q0 = dot(A.xyz, o) - A.w;
    float b = dot(A.xyz, u);
    float q1 = q0 + L * b;
    float k0 = floor(0.5 * (q0 + 1.0));
    float r0 = q0 - 2.0 * k0;
    float k1 = floor(0.5 * (q1 + 1.0));
    float r1 = q1 - 2.0 * k1;
    bool crossed = k1 != k0;
    float dir = sign(b);
    float inv_b = 1.0 / (crossed ? b : 1.0);                              // (b != 0 when crossed)
    float s_first = crossed ? clamp((dir - r0) * inv_b, 0.0, L) : L;      // leaves tile k0
    float s_last = crossed ? clamp(L - (r1 + dir) * inv_b, s_first, L) : L;   // enters tile k1
    return s_first * fog_poly{{id}}_mean(r0, r0 + s_first * b)
         + (L - s_last) * fog_poly{{id}}_mean(r1 - (L - s_last) * b, r1)
         + (s_last - s_first) * fog_poly[{{h}} + 1].x;
}

float fog_rho_poly{{id}}(vec3 x) {
    vec4 A = fog_poly[{{h}}];
    float q = dot(A.xyz, x) - A.w;
    return fog_poly{{id}}_value(q - 2.0 * floor(0.5 * (q + 1.0)));
}
