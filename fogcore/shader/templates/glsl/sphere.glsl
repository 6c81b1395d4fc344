// ---- sphere: rho = w / (c + d max(0, |x - centre|^2 - R^2)) ----
// fog_sphere[2i] = (centre', w / s), fog_sphere[2i + 1] = (c / s, d / s, R^2, s / c), s = max(c, d) (see point)
uniform vec4 fog_sphere[{{vec4_count}}];

// exterior excess e(g) = g^2 - (R^2 - h^2), written (g - xc)(g + xc) when the ray crosses the sphere
float fog_sphere_excess(float g, bool crosses, float xc, float h2, float rad2) {
    return max(crosses ? (g - xc) * (g + xc) : (h2 - rad2) + g * g, 0.0);
}

// Inside l_in / c; the two exterior pieces by the inverse-quadratic form (integrals.potentials, the sphere), whose
// r2 < 0 branch is the log (artanh) form of A^2 = c/d + h^2 - R^2 < 0. Each exterior piece lies on one
// side of the closest approach, so its angle atan2(r delta, den) is in [0, pi/2): the two angles add as
// the argument of a complex product (one atan for both), the two artanh as one log.
float fog_tau_sphere(int i, vec3 o, vec3 p, vec3 u, float L) {
    vec4 A = fog_sphere[2 * i];
    vec4 B = fog_sphere[2 * i + 1];
    float c = B.x, d = B.y, rad2 = B.z;
    vec3 q = o - A.xyz;
    float g0 = dot(q, u);
    vec3 perp = q - g0 * u;
    float h2 = dot(perp, perp);
    float g1 = g0 + L;
    bool crosses = h2 < rad2;
    float xc = sqrt(crosses ? rad2 - h2 : 0.0);
    float r2 = d * (c + d * (h2 - rad2));
    float r = sqrt(abs(r2));
    float inv_r = 1.0 / r;                  // (r = 0: only the r2 = 0 branch below is kept)
    float k = r / d;
    // piece 1: side before the core, [g0, b1]; piece 2: side after it, [a2, g1]; their lengths from the
    // distances along the ray (sb1, sa2 in [0, L]), not as differences of g (about |centre - eye|: at
    // 1e9 a float32 g has no digit of a short ray)
    float sb1 = clamp(-xc - g0, 0.0, L);
    float sa2 = clamp(xc - g0, 0.0, L);
    float interior = max(sa2 - sb1, 0.0) * B.w;
    float b1 = g0 + sb1;
    float a2 = g0 + sa2;
    float e0 = fog_sphere_excess(g0, crosses, xc, h2, rad2);
    float e1 = fog_sphere_excess(b1, crosses, xc, h2, rad2);
    float e2 = fog_sphere_excess(a2, crosses, xc, h2, rad2);
    float e3 = fog_sphere_excess(g1, crosses, xc, h2, rad2);
    float delta1 = sb1, delta2 = L - sa2;
    float den1 = fog_iq_den(delta1, e0, e1, g0, b1, c, d);
    float den2 = fog_iq_den(delta2, e2, e3, a2, g1, c, d);
    float inv_dens = 1.0 / (den1 * den2);  // one division for both (den >= c > 0)
    float ratio1 = delta1 > 0.0 ? delta1 * den2 * inv_dens : 0.0;
    float ratio2 = delta2 > 0.0 ? delta2 * den1 * inv_dens : 0.0;
    float z1 = r * ratio1, z2 = r * ratio2;
    float zz1 = z1 * z1, zz2 = z2 * z2;
    float zmax = max(z1, z2);
    // r2 > 0: atan2(z1) + atan2(z2) = arg((1 + i z1)(1 + i z2)), both angles in [0, pi/2)
    float atan_branch = zmax < 1.0e-3
        ? ratio1 * (1.0 - zz1 * (1.0 / 3.0)) + ratio2 * (1.0 - zz2 * (1.0 / 3.0))
        : fog_atan2(z1 + z2, 1.0 - z1 * z2) * inv_r;
    // r2 < 0: artanh(z1) + artanh(z2) = 0.5 (log((1 + z1) / (1 - z1)) + log((1 + z2) / (1 - z2))), 0 <= z < 1;
    // 1 - z without cancellation near 1: den - r delta = (c + d e_near)(|g_far| + k) / (|g_near| + k)
    // (as numerator / denominator pairs). One log per piece: each argument is at most about den / c, and
    // their product, one log for both, overflowed float32 for c / d below about 1e-18 (a ray past the
    // core's surface, where the density is w / c).
    bool near1 = z1 < 0.5, near2 = z2 < 0.5;
    float omz1_num = near1 ? 1.0 - z1 : (c + d * e1) * (-g0 + k);
    float omz1_den = near1 ? 1.0 : (-b1 + k) * den1;
    float omz2_num = near2 ? 1.0 - z2 : (c + d * e2) * (g1 + k);
    float omz2_den = near2 ? 1.0 : (a2 + k) * den2;
    float s1 = 1.0 + zz1 * (1.0 / 3.0 + zz1 * (0.2 + zz1 * (1.0 / 7.0 + zz1 * (1.0 / 9.0))));
    float s2 = 1.0 + zz2 * (1.0 / 3.0 + zz2 * (0.2 + zz2 * (1.0 / 7.0 + zz2 * (1.0 / 9.0))));
    float artanh_branch = zmax < 0.1
        ? ratio1 * s1 + ratio2 * s2
        : 0.5 * (log((1.0 + z1) * omz1_den / omz1_num) + log((1.0 + z2) * omz2_den / omz2_num)) * inv_r;
    float outside = r2 > 0.0 ? atan_branch : (r2 < 0.0 ? artanh_branch : ratio1 + ratio2);
    return A.w * (interior + outside);
}

float fog_rho_sphere(int i, vec3 x) {
    vec4 A = fog_sphere[2 * i];
    vec4 B = fog_sphere[2 * i + 1];
    vec3 r = x - A.xyz;
    return A.w / (B.x + B.y * max(dot(r, r) - B.z, 0.0));
}
