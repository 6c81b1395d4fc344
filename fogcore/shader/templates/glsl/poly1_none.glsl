// Clip the segment to the slab |q| <= 1 (integrals.polynomial._box_interval), integrate the piece in closed form.
float fog_tau_poly{{id}}(vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_poly[{{h}}];
    float q0 = dot(A.xyz, o) - A.w;
    float b = dot(A.xyz, u);
    float e1 = (-1.0 - q0) / b;
    float e2 = (1.0 - q0) / b;
    bool inside = abs(q0) <= 1.0;
    float enter = b == 0.0 ? (inside ? -FOG_BIG : FOG_BIG) : min(e1, e2);
    float leave = b == 0.0 ? (inside ? FOG_BIG : -FOG_BIG) : max(e1, e2);
    float lo = min(max(enter, 0.0), L);
    float hi = max(min(leave, L), lo);
    return (hi - lo) * fog_poly{{id}}_mean(q0 + lo * b, q0 + hi * b);
}

float fog_rho_poly{{id}}(vec3 x) {
    vec4 A = fog_poly[{{h}}];
    float q = dot(A.xyz, x) - A.w;
    return abs(q) <= 1.0 ? fog_poly{{id}}_value(q) : 0.0;
}
