// The adaptive method's cell pass (fogcore.adaptive): one fragment per lattice cell (i, j), between
// lattice nodes (i, j) and (i + 1, j + 1) of u_fog (the lattice: (f, C_fog) per node). Writes 1 where
// the cell is refined (its pixels computed by the closed form), 0 where it is interpolated: refined
// unless its fog is smooth (the corners agree on sky or geometry, and the curvature estimate
// max (|d2x f| + |d2y f|) / 8 over the corners is within the tolerance) and every pixel of the cell is
// on the corners' surface (same sky / geometry class, 1 / depth within the relative depth tolerance
// of the corners' bilinear one). A node's g is the scene pass's 1 / depth at its pixel
// min(node, image - 1), as the pixels' are.

uniform sampler2D u_fog;
uniform sampler2D u_color;           // the scene pass's colour; alpha: 1 / view depth (0: sky)
uniform ivec2 u_fog_size;            // the lattice's size
uniform vec2 u_adaptive_tolerance;   // (tolerance, relative depth tolerance)

layout(location = 0) out float out_refine;

float lattice_f(ivec2 i) {
    return texelFetch(u_fog, clamp(i, ivec2(0), u_fog_size - 1), 0).x;
}

// (|d2x f| + |d2y f|) / 8 at corner i of value f (neighbours clamped: edges repeated)
float curvature(ivec2 i, float f) {
    float d2x = lattice_f(i - ivec2(1, 0)) - 2.0 * f + lattice_f(i + ivec2(1, 0));
    float d2y = lattice_f(i - ivec2(0, 1)) - 2.0 * f + lattice_f(i + ivec2(0, 1));
    return (abs(d2x) + abs(d2y)) * 0.125;
}

float node_g(ivec2 i) {
    return texelFetch(u_color, min(i << FOG_LATTICE_SHIFT, u_image_size - 1), 0).a;
}

void main() {
    const int STEP = 1 << FOG_LATTICE_SHIFT;
    ivec2 i0 = ivec2(gl_FragCoord.xy);
    ivec2 i1 = i0 + 1;
    ivec2 c10 = ivec2(i1.x, i0.y), c01 = ivec2(i0.x, i1.y);
    vec4 F = vec4(lattice_f(i0), lattice_f(c10), lattice_f(c01), lattice_f(i1));
    vec4 G = vec4(node_g(i0), node_g(c10), node_g(c01), node_g(i1));
    bvec4 hits = greaterThan(G, vec4(0.0));
    bool same_class = all(hits) || !any(hits);
    float estimate = max(max(curvature(i0, F.x), curvature(c10, F.y)), max(curvature(c01, F.z), curvature(i1, F.w)));
    bool refine = !(same_class && estimate <= u_adaptive_tolerance.x);
    // every pixel of the cell, [x0, x0 + STEP) on each axis (clamped to the image: an edge pixel tested twice)
    ivec2 x0 = i0 << FOG_LATTICE_SHIFT;
    ivec2 edge = u_image_size - 1;
    bool hit = G.x > 0.0;
    // g_lin = G00 + (G10 - G00) tx + (G01 - G00) ty + (G00 - G10 - G01 + G11) tx ty, per row a line in tx
    const float INV_STEP = 1.0 / float(STEP);
    float gx = G.y - G.x, gy = G.z - G.x, gxy = G.x - G.y - G.z + G.w;
    float tol = u_adaptive_tolerance.y;
    for (int dy = 0; dy < STEP; ++dy) {
        int py = min(x0.y + dy, edge.y);
        float ty = float(py - x0.y) * INV_STEP;
        float base = G.x + gy * ty, slope = (gx + gxy * ty) * INV_STEP;
        for (int dx = 0; dx < STEP; ++dx) {
            int px = min(x0.x + dx, edge.x);
            float g = texelFetch(u_color, ivec2(px, py), 0).a;   // 1 / view depth, 0 for the sky (scene pass)
            float g_lin = base + slope * float(px - x0.x);
            refine = refine || ((g > 0.0) != hit) || abs(g - g_lin) > tol * g;
        }
    }
    out_refine = refine ? 1.0 : 0.0;
}
