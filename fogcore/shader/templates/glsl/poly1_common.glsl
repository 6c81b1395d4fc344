// ---- polynomial {{id}}: 1 axis, degree {{degree}}, tiling {{tiling}} ----
// fog_poly[{{h}}] = (a / C, offset' / C): q = dot(.xyz, x) - .w; fog_poly[{{h}} + 1].x = w * mean of the
// control values (= w * the curve's mean over a period); then w * power coefficients of B(q) and of its
// antiderivative (see fogcore.families.polynomial).
float fog_poly{{id}}_value(float r) {
{{value_body}}
}

// (G(rb) - G(ra)) / (rb - ra) for G the antiderivative of w B: the divided difference evaluated by two
// interleaved Horner recurrences (no cancellation as rb -> ra, where it tends to w B(ra)).
float fog_poly{{id}}_mean(float ra, float rb) {
{{mean_body}}
}
