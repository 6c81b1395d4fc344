// ---- polynomial {{id}}: {{axes}} axes, degrees {{degrees}}, tiling {{tiling}} ----
// fog_poly[{{h}} + k] = (a_k / C_k, offset'_k / C_k): q_k = dot(.xyz, x) - .w; fog_poly[{{mean_index}}].x =
// w * mean of the control values; then w * tensor power coefficients of B (see fogcore.families.polynomial).
{{vec}} fog_poly{{id}}_q(vec3 x) {
    return {{q_expr}};
}

{{vec}} fog_poly{{id}}_slope(vec3 u) {
    return {{slope_expr}};
}

// w B(r), tensor Horner in the power basis of q on [-1, 1] (bernstein.to_power), unrolled or as loops
// over fog_poly (fogcore.shader.glsl.UNROLLED_MAX_VALUES)
float fog_poly{{id}}_value({{vec}} r) {
{{value_body}}
}

// One piece inside one tile: integral over [sa, sb] of w B(anchor + s slope) ds by {{nodes}}-node
// Gauss-Legendre, exact for the degree-{{line_degree}} polynomial in s (integrals.polynomial._integrate_pieces).
float fog_poly{{id}}_piece({{vec}} anchor, {{vec}} slope, float sa, float sb) {
    float ds = sb - sa;
    float acc = 0.0;
    for (int g = 0; g < {{nodes}}; ++g) {
        acc += FOG_GL{{nodes}}_W[g] * fog_poly{{id}}_value(anchor + (sa + ds * FOG_GL{{nodes}}_X[g]) * slope);
    }
    return ds * acc;
}
