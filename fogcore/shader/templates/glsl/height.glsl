// ---- height: rho = w exp(-falloff (y - base)) ----
// fog_height[i] = (falloff, base', w, 0), base' = base + wind shift_y - origin_y
uniform vec4 fog_height[{{vec4_count}}];

// Exponents are capped at 80 (numpy: 700, integrals.projections.HEIGHT_EXPONENT_CAP): exp(80) ~ 5.5e34 leaves
// float32 (max 3.4e38, ln = 88.7) a factor 6e3 for w L before tau overflows, as 700 leaves float64 (709.8)
// 1.8e4; past the cap tau exceeds 100 for any w L above 2e-33, where exp(-tau) is 0 in float32 either way.
const float FOG_MAX_EXPONENT = 80.0;

// w L exp(min(hi, cap)) e, a = -falloff (y - base), hi / lo the larger / smaller end exponent, x = hi - lo:
// below the cap e = E(x) = -expm1(-x) / x; a segment crossing it is saturated over (hi - cap) / x of its length
// and exponential over the rest, e = (-expm1(-(cap - lo)) + hi - cap) / (hi - lo), and e = 1 when lo >= cap
// (integrals.projections, the height term). Multiplied as (w L) (exp e): L = 0 gives 0, not 0 * inf.
float fog_tau_height(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 H = fog_height[i];
    float a0 = -H.x * (o.y - H.y);
    float a1 = -H.x * (p.y - H.y);
    float hi = max(a0, a1);
    float lo = min(a0, a1);
    float x = abs(H.x * (p.y - o.y));
    bool capped = hi > FOG_MAX_EXPONENT;
    float below = capped ? max(FOG_MAX_EXPONENT - lo, 0.0) : x;    // the exponential part's exponent range
    float ratio = fog_expm1_ratio(below);
    float span = hi - lo;
    float saturated = span > 0.0 ? (below * ratio + (hi - max(lo, FOG_MAX_EXPONENT))) / span : 1.0;
    return (H.z * L) * (exp(min(hi, FOG_MAX_EXPONENT)) * (capped ? saturated : ratio));
}

float fog_rho_height(int i, vec3 x) {
    vec4 H = fog_height[i];
    return H.z * exp(min(-H.x * (x.y - H.y), FOG_MAX_EXPONENT));
}
