// Clip the segment to the box |q_k| <= 1 (integrals.polynomial._box_interval): one piece, no walk.
float fog_tau_poly{{id}}(vec3 o, vec3 p, vec3 u, float L) {
    {{vec}} q0 = fog_poly{{id}}_q(o);
    {{vec}} slope = fog_poly{{id}}_slope(u);
    {{vec}} e1 = (-1.0 - q0) / slope;
    {{vec}} e2 = (1.0 - q0) / slope;
    {{bvec}} flat_axis = equal(slope, {{vec}}(0.0));
    {{bvec}} inside = lessThanEqual(abs(q0), {{vec}}(1.0));
    {{vec}} enter = mix(min(e1, e2), mix({{vec}}(FOG_BIG), {{vec}}(-FOG_BIG), inside), flat_axis);
    {{vec}} leave = mix(max(e1, e2), mix({{vec}}(-FOG_BIG), {{vec}}(FOG_BIG), inside), flat_axis);
    float lo = min(max(fog_max_component(enter), 0.0), L);
    float hi = max(min(fog_min_component(leave), L), lo);
    return fog_poly{{id}}_piece(q0, slope, lo, hi);
}

float fog_rho_poly{{id}}(vec3 x) {
    {{vec}} q = fog_poly{{id}}_q(x);
    return all(lessThanEqual(abs(q), {{vec}}(1.0))) ? fog_poly{{id}}_value(q) : 0.0;
}
