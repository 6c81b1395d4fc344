// ---- fogcore.shader.glsl: shared closed-form helpers (float32 versions of fogcore/integrals/) ----
// Every helper is a pure function of its arguments; the family code below calls them.

const float FOG_PI = 3.14159265358979;
const float FOG_HALF_SQRT_PI = 0.886226925452758;
const float FOG_BIG = 1.0e30;           // "no crossing" (finite, so 0 * FOG_BIG stays 0)

// sin(x) / x, 1 at 0 (series below |x| = 1e-2, error < x^6 / 5040).
float fog_sinc(float x) {
    float x2 = x * x;
    return abs(x) < 1.0e-2 ? 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * 0.05) : sin(x) / x;
}

// -expm1(-x) / x for x >= 0 (height fog). GLSL has no expm1: series below 0.1 (error < x^6 / 5040),
// above it 1 - exp(-x) loses at most eps / 0.1 relative.
float fog_expm1_ratio(float x) {
    if (x < 0.1) {
        return 1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x * (1.0 / 120.0 - x * (1.0 / 720.0)))));
    }
    return (1.0 - exp(-x)) / x;
}

// atan2(y, x) for y >= 0 (in [0, pi]) to float32 accuracy (1.2e-7 relative on llvmpipe against float64).
// The GL's own atan need not be: llvmpipe's (Mesa 22.3) is 2.1e-5 relative off at small arguments (measured),
// which the point / line / sphere forms passed on whole (their tau is atan(z) / r). Same cost: one division
// (t = min / max, the builtin's own range reduction), then atan(t) on [0, 1] as t (1 + s q(s)), s = t^2, q of
// degree 7 fitted for relative error (Lawson's minimax iteration).
float fog_atan2(float y, float x) {
    float ax = abs(x);
    float t = min(y, ax) / max(max(y, ax), 1.0e-30);
    float s = t * t;
    float a = t * (1.0 + s * (-3.333315268e-01 + s * (1.999377146e-01 + s * (-1.421104384e-01 + s * (1.066595866e-01
              + s * (-7.552115015e-02 + s * (4.321067872e-02 + s * (-1.636719676e-02 + s * 2.920508726e-03))))))));
    a = y > ax ? 0.5 * FOG_PI - a : a;
    return x < 0.0 ? FOG_PI - a : a;
}

// Cost note (llvmpipe, the CPU rasteriser this must run on): both sides of every `if` are executed,
// even on a uniform condition, so the forms below are written with selects and as few
// transcendental calls as possible over all of their branches.

// integral over a piece [sa, sb] of ds / (c + d e(s)), e a convex quadratic in s: the "atan point form"
// shared by point, line, the finite line's ends and the sphere's exterior (sphere.glsl). Mirror of
// integrals.potentials._inverse_quadratic (den formed from the far end of the piece, a sum of non-negative terms
// unless the piece straddles the closest approach; branch on the sign of r2):
//   r2 > 0: atan2(r delta, den) / r       r2 < 0: artanh(r delta / den) / r       r2 = 0: delta / den
// float32 additions: the sphere's branches switch to their series (delta / den) (1 -/+ z^2/3 ...) for small
// z = r delta / den (no 0/0 as r -> 0; GLSL has no log1p).

// den of a piece, formed from its end on the far side of the closest approach.
float fog_iq_den(float delta, float ea, float eb, float ga, float gb, float c, float d) {
    return gb <= 0.0 ? c + d * (eb - gb * delta) : c + d * (ea + ga * delta);
}

// The r2 >= 0 case alone (point, line, finite line: r2 = d (c + d h^2) or d (alpha c + d triple^2)):
// atan2(r delta, den) / r by fog_atan2 (its one division; accurate for small arguments, so no series is needed)
// and 1 / r by inversesqrt. r2 is floored at 1e-30: for r2 = 0 (d = 0) the angle is then 1e-15 delta / den and the
// result delta / den (the atan's z^2 / 3 is 1e-22 at most there). The sphere, where r2 may be negative, has its
// own (sphere.glsl).
float fog_atan_form(float delta, float ea, float eb, float ga, float gb, float c, float d, float r2) {
    float den = fog_iq_den(delta, ea, eb, ga, gb, c, d);
    float floored = max(r2, 1.0e-30);
    float inv_r = inversesqrt(floored);
    float angle = fog_atan2(floored * inv_r * delta, den);
    return delta > 0.0 ? angle * inv_r : 0.0;
}

// integral over [sa, sb] of ds / (c + d |q + s u|^2), q = O - centre (integrals.potentials, the point).
float fog_point_form(vec3 q, vec3 u, float sa, float sb, float c, float d) {
    float g0 = dot(q, u);
    vec3 perp = q - g0 * u;
    float h2 = dot(perp, perp);
    float ga = g0 + sa;
    float gb = g0 + sb;
    return fog_atan_form(sb - sa, h2 + ga * ga, h2 + gb * gb, ga, gb, c, d, d * (c + d * h2));
}

// integral over [sa, sb] of ds / (c + d dist^2(O + s u, infinite line)), w = O - line point,
// v the unit line direction (integrals.potentials, the line; never divides by alpha = |u_perp|^2).
float fog_line_form(vec3 w, vec3 u, vec3 v, float sa, float sb, float c, float d) {
    float a = dot(u, v);
    vec3 up = u - a * v;
    vec3 wp = w - dot(w, v) * v;
    float alpha = dot(up, up);
    float triple = dot(w, cross(u, v));
    vec3 pa = wp + sa * up;
    vec3 pb = wp + sb * up;
    return fog_atan_form(sb - sa, dot(pa, pa), dot(pb, pb), dot(up, pa), dot(up, pb),
                         c, d, d * (alpha * c + d * triple * triple));
}

// exp(-h) erfc(a) = exp(-(h + a^2)) erfcx(a) for a >= 0, folded into one exp (never overflows).
// erfc by the Chebyshev fit of Numerical Recipes (erfcc), fractional error < 1.2e-7 for all a >= 0.
float fog_erfc_scaled(float a, float h) {
    float t = 1.0 / (1.0 + 0.5 * a);
    float p = -1.26551223 + t * (1.00002368 + t * (0.37409196 + t * (0.09678418 + t * (-0.18628806
              + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    return t * exp(p - h - a * a);
}

// exp(-hp) * integral from ta to ta + delta of exp(-t^2) dt, delta >= 0 (integrals.gaussian._gauss_integral):
// short intervals by the mid-point series, one-sided ones by the erfc tails (no erf cancellation),
// straddling ones as 2 - erfc - erfc; written with selects (4 exps in all). float32: the series is
// used below delta (1 + |m|) < 0.1 (float64 uses 1e-2); its truncation error there is < 1e-9 relative.
// delta is the caller's exact length (scaled), not the difference of two rounded ends.
float fog_gauss_integral(float ta, float delta, float hp) {
    float tb = ta + delta;
    float m = 0.5 * (ta + tb);
    float m2 = m * m;
    float d2 = delta * delta;
    // (m2 capped in the polynomial: beyond 1e4 the exp is 0 in float32, and 0 * inf was NaN for a far centre)
    float mp = min(m2, 1.0e4);
    float series = delta * exp(-(hp + m2)) * (1.0 + d2 * (4.0 * mp - 2.0) * (1.0 / 24.0)
                   + d2 * d2 * (16.0 * mp * mp - 48.0 * mp + 12.0) * (1.0 / 1920.0));
    bool right = ta >= 0.0;                     // [ta, tb] on the right of 0
    bool left = tb <= 0.0;                      // on the left (mirrored)
    bool straddles = !(right || left);
    float a1 = right ? ta : (left ? -tb : tb);
    float a2 = right ? tb : -ta;
    float e1 = fog_erfc_scaled(a1, hp);
    float e2 = fog_erfc_scaled(a2, hp);
    float tails = FOG_HALF_SQRT_PI * (straddles ? 2.0 * exp(-hp) - e1 - e2 : e1 - e2);
    return delta * (1.0 + abs(m)) < 0.1 ? series : tails;
}

float fog_min_component(vec2 v) { return min(v.x, v.y); }
float fog_min_component(vec3 v) { return min(min(v.x, v.y), v.z); }
float fog_max_component(vec2 v) { return max(v.x, v.y); }
float fog_max_component(vec3 v) { return max(max(v.x, v.y), v.z); }
