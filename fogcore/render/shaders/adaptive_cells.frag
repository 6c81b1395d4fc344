// The adaptive method's cell pass (fogcore.adaptive): one fragment per lattice cell (i, j), between
// lattice samples (i, j) and (i + 1, j + 1) of u_fog (the lattice: (f, g, hit, 0) per sample). Writes
// the cell's four corner f (order 00, 10, 01, 11: x then y), so the composite interpolates a pixel
// from one fetch, and whether the cell is refined (1) or interpolated (0): refined unless its fog is
// smooth (corners agree on sky or geometry, and the curvature estimate max (|d2x f| + |d2y f|) / 8
// over the corners is within the tolerance) and every pixel of the cell is
// on the corners' surface (same sky / geometry class, 1 / depth within the relative depth tolerance
// of the corners' bilinear one).

uniform sampler2D u_fog;
uniform sampler2D u_color;           // the scene pass's colour; alpha: 1 / view depth (0: sky)
uniform ivec2 u_fog_size;            // the lattice's size
uniform vec2 u_adaptive_tolerance;   // (tolerance, relative depth tolerance)

layout(location = 0) out vec4 out_cell_f;
layout(location = 1) out float out_refine;

float lattice_f(ivec2 i) {
    return texelFetch(u_fog, clamp(i, ivec2(0), u_fog_size - 1), 0).x;
}

// (|d2x f| + |d2y f|) / 8 at corner i of value f (neighbours clamped: edges repeated)
float curvature(ivec2 i, float f) {
    float d2x = lattice_f(i - ivec2(1, 0)) - 2.0 * f + lattice_f(i + ivec2(1, 0));
    float d2y = lattice_f(i - ivec2(0, 1)) - 2.0 * f + lattice_f(i + ivec2(0, 1));
    return (abs(d2x) + abs(d2y)) * 0.125;
}

void main() {
    const int STEP = 1 << FOG_LATTICE_SHIFT;
    ivec2 last = u_fog_size - 1;
    ivec2 last_cell = max(last - 1, ivec2(0));
    ivec2 i0 = min(ivec2(gl_FragCoord.xy), last_cell);
    ivec2 i1 = min(i0 + 1, last);
    ivec2 c10 = ivec2(i1.x, i0.y), c01 = ivec2(i0.x, i1.y);
    vec4 a = texelFetch(u_fog, i0, 0), b = texelFetch(u_fog, c10, 0);
    vec4 c = texelFetch(u_fog, c01, 0), e = texelFetch(u_fog, i1, 0);
    vec4 F = vec4(a.x, b.x, c.x, e.x), G = vec4(a.y, b.y, c.y, e.y);
    bvec4 hits = greaterThan(G, vec4(0.0));
    bool same_class = all(hits) || !any(hits);
    float estimate = max(max(curvature(i0, F.x), curvature(c10, F.y)), max(curvature(c01, F.z), curvature(i1, F.w)));
    bool refine = !(same_class && estimate <= u_adaptive_tolerance.x);
    // every pixel of the cell: [x0, x0 + STEP) on each axis, up to the image's last pixel for the last cell
    ivec2 x0 = min(i0 << FOG_LATTICE_SHIFT, u_image_size - 1);
    ivec2 x1 = min(i1 << FOG_LATTICE_SHIFT, u_image_size - 1);
    ivec2 step_end = min(x0 + STEP, u_image_size);
    ivec2 end = ivec2(i0.x == last_cell.x ? u_image_size.x : step_end.x, i0.y == last_cell.y ? u_image_size.y : step_end.y);
    vec2 inv_span = 1.0 / vec2(max(x1 - x0, ivec2(1)));
    bool hit = G.x > 0.0;
    // g_lin = G00 + (G10 - G00) tx + (G01 - G00) ty + (G00 - G10 - G01 + G11) tx ty, per row a line in tx
    float gx = G.y - G.x, gy = G.z - G.x, gxy = G.x - G.y - G.z + G.w;
    float tol = u_adaptive_tolerance.y;
    for (int dy = 0; dy <= STEP; ++dy) {
        int py = min(x0.y + dy, end.y - 1);                   // (clamped: a row of the cell tested twice)
        float ty = float(py - x0.y) * inv_span.y;
        float base = G.x + gy * ty, slope = (gx + gxy * ty) * inv_span.x;
        for (int dx = 0; dx <= STEP; ++dx) {
            int px = min(x0.x + dx, end.x - 1);
            float g = texelFetch(u_color, ivec2(px, py), 0).a;   // 1 / view depth, 0 for the sky (scene pass)
            float g_lin = base + slope * float(px - x0.x);
            refine = refine || ((g > 0.0) != hit) || abs(g - g_lin) > tol * g;
        }
    }
    out_cell_f = F;
    out_refine = refine ? 1.0 : 0.0;
}
