// ---- height: rho = w exp(-falloff (y - base)) ----
// fog_height[i] = (falloff, base', w, 0), base' = base + wind shift_y - origin_y
uniform vec4 fog_height[{{vec4_count}}];

// exponents are capped at 80 (exp(80) ~ 5.5e34 < float max): beyond it tau is astronomically large anyway.
const float FOG_MAX_EXPONENT = 80.0;

// L exp(max(a0, a1)) E(-|a1 - a0|), a = -falloff (y - base), E(x) = expm1(x) / x (integrals.projections, the height term).
float fog_tau_height(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 H = fog_height[i];
    float a0 = -H.x * (o.y - H.y);
    float a1 = -H.x * (p.y - H.y);
    float x = abs(H.x * (p.y - o.y));
    return H.z * L * exp(min(max(a0, a1), FOG_MAX_EXPONENT)) * fog_expm1_ratio(x);
}

float fog_rho_height(int i, vec3 x) {
    vec4 H = fog_height[i];
    return H.z * exp(min(-H.x * (x.y - H.y), FOG_MAX_EXPONENT));
}
