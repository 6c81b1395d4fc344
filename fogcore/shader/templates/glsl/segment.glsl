// ---- line with a length (a segment from point to point + length v) ----
// fog_segment[3i] = (point', w / s), fog_segment[3i + 1] = (unit direction, c / s),
// fog_segment[3i + 2] = (d / s, length, 0, 0), s = max(c, d) (see point)
uniform vec4 fog_segment[{{vec4_count}}];

// Split where t = (x - point) . v crosses 0 and length: the end met first (point form), the line form
// between, the other end (point form); any piece may be empty (integrals.potentials, the line).
float fog_tau_segment(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_segment[3 * i];
    vec4 B = fog_segment[3 * i + 1];
    vec4 C = fog_segment[3 * i + 2];
    vec3 v = B.xyz;
    float c = B.w, d = C.x, len = C.y;
    vec3 w = o - A.xyz;
    float a = dot(u, v);
    float t0 = dot(w, v);
    float lo, hi;
    if (a == 0.0) {                                   // t = t0 along the whole segment
        lo = t0 < 0.0 ? L : 0.0;
        hi = t0 > len ? 0.0 : L;
    } else {
        float s_start = clamp(-t0 / a, 0.0, L);       // where t = 0
        float s_end = clamp((len - t0) / a, 0.0, L);  // where t = length
        lo = a >= 0.0 ? s_start : s_end;
        hi = a >= 0.0 ? s_end : s_start;
    }
    vec3 first_end = a >= 0.0 ? vec3(0.0) : len * v;  // the end met on [0, lo]
    vec3 last_end = a >= 0.0 ? len * v : vec3(0.0);   // the end met on [hi, L]
    float tau = fog_point_form(w - first_end, u, 0.0, lo, c, d)
              + fog_line_form(w, u, v, lo, hi, c, d)
              + fog_point_form(w - last_end, u, hi, L, c, d);
    return A.w * tau;
}

float fog_rho_segment(int i, vec3 x) {
    vec4 A = fog_segment[3 * i];
    vec4 B = fog_segment[3 * i + 1];
    vec4 C = fog_segment[3 * i + 2];
    vec3 w = x - A.xyz;
    vec3 r = w - clamp(dot(w, B.xyz), 0.0, C.y) * B.xyz;
    return A.w / (B.w + C.x * dot(r, r));
}
