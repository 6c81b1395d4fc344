// Walk the tile crossings of all axes in order of arc length (a DDA); the tile of a piece is read at
// its mid-point (as integrals.polynomial). Segments crossing at most FOG_MAX_TILE_STEPS
// boundaries are exact; otherwise the first FOG_MAX_TILE_STEPS + 1 pieces are, the rest of the segment
// is integrated as its length times the mean over a tile (exact for whole tiles) and
// fog_tile_walk_truncated is set.
float fog_tau_poly{{id}}(vec3 o, vec3 p, vec3 u, float L) {
    {{vec}} q0 = fog_poly{{id}}_q(o);
    {{vec}} slope = fog_poly{{id}}_slope(u);
    {{bvec}} moving = notEqual(slope, {{vec}}(0.0));
    {{vec}} dir = sign(slope);
    {{vec}} boundary = 2.0 * floor(0.5 * (q0 + 1.0)) + dir;     // next tile edge along each axis
    {{vec}} inv_slope = 1.0 / mix({{vec}}(1.0), slope, moving);       // one division per axis, not per step
    {{vec}} s_next = mix({{vec}}(FOG_BIG), (boundary - q0) * inv_slope, moving);
    float s = 0.0;
    float tau = 0.0;
    for (int crossing = 0; crossing <= FOG_MAX_TILE_STEPS; ++crossing) {
        // never behind s: float32 rounds q0 + 1 up to the boundary for q0 half an ulp below it, so the first
        // s_next can be negative (a backwards piece, 16 units long at slope 4e-9); the piece is empty instead
        float sb = clamp(fog_min_component(s_next), s, L);
        {{vec}} tile = floor(0.5 * (q0 + (0.5 * (s + sb)) * slope + 1.0));
        tau += fog_poly{{id}}_piece(q0 - 2.0 * tile, slope, s, sb);
        s = sb;
        if (sb >= L) break;
{{advance}}
    }
    if (s < L) {
        tau += (L - s) * fog_poly[{{mean_index}}].x;
        fog_tile_walk_truncated = true;
    }
    return tau;
}

float fog_rho_poly{{id}}(vec3 x) {
    {{vec}} q = fog_poly{{id}}_q(x);
    return fog_poly{{id}}_value(q - 2.0 * floor(0.5 * (q + 1.0)));
}
