// The adaptive method's cell pass (fogcore.adaptive): one fragment per lattice cell (i, j), between
// lattice nodes (i, j) and (i + 1, j + 1) of u_fog (the lattice: (f, C_fog) per node). Writes 1 where
// the cell is refined (its pixels computed by the closed form), 0 where it is interpolated: refined
// unless its fog is smooth (the corners agree on sky or geometry, and the curvature estimate
// max (|d2x v| + |d2y v|) / 8 over the corners, of v = f and of each channel of C_fog, is within the
// tolerance) and every pixel of the cell is
// on the corners' surface (same sky / geometry class, 1 / depth within the relative depth tolerance
// of the corners' bilinear one). A node's g is the scene pass's 1 / depth at its pixel
// min(node, image - 1), as the pixels' are.

#extension GL_ARB_gpu_shader5 : enable
uniform sampler2D u_fog;
uniform sampler2D u_color;           // the scene pass's colour; alpha: 1 / view depth (0: sky)
uniform ivec2 u_fog_size;            // the lattice's size
uniform vec2 u_adaptive_tolerance;   // (tolerance, relative depth tolerance)

layout(location = 0) out float out_refine;

vec4 lattice(ivec2 i) {
    return texelFetch(u_fog, clamp(i, ivec2(0), u_fog_size - 1), 0);
}

// max over (f, C_fog.rgb) of (|d2x| + |d2y|) / 8 at corner i of value v (neighbours clamped: edges repeated)
float curvature(ivec2 i, vec4 v) {
    vec4 d2x = lattice(i - ivec2(1, 0)) - 2.0 * v + lattice(i + ivec2(1, 0));
    vec4 d2y = lattice(i - ivec2(0, 1)) - 2.0 * v + lattice(i + ivec2(0, 1));
    vec4 e = (abs(d2x) + abs(d2y)) * 0.125;
    return max(max(e.x, e.y), max(e.z, e.w));
}

float node_g(ivec2 i) {
    return texelFetch(u_color, min(i << FOG_LATTICE_SHIFT, u_image_size - 1), 0).a;
}

void main() {
    const int STEP = 1 << FOG_LATTICE_SHIFT;
    ivec2 i0 = ivec2(gl_FragCoord.xy);
    ivec2 i1 = i0 + 1;
    ivec2 c10 = ivec2(i1.x, i0.y), c01 = ivec2(i0.x, i1.y);
    vec4 v00 = lattice(i0), v10 = lattice(c10), v01 = lattice(c01), v11 = lattice(i1);
    vec4 G = vec4(node_g(i0), node_g(c10), node_g(c01), node_g(i1));
    bvec4 hits = greaterThan(G, vec4(0.0));
    bool same_class = all(hits) || !any(hits);
    float estimate = max(max(curvature(i0, v00), curvature(c10, v10)), max(curvature(c01, v01), curvature(i1, v11)));
    bool refine = !(same_class && estimate <= u_adaptive_tolerance.x);
    // every pixel of the cell, [x0, x0 + STEP) on each axis (clamped to the image: an edge pixel tested twice)
    ivec2 x0 = i0 << FOG_LATTICE_SHIFT;
    ivec2 edge = u_image_size - 1;
    bool hit = G.x > 0.0;
    // g_lin = G00 + (G10 - G00) tx + (G01 - G00) ty + (G00 - G10 - G01 + G11) tx ty, per row a line in tx
    const float INV_STEP = 1.0 / float(STEP);
    float gx = G.y - G.x, gy = G.z - G.x, gxy = G.x - G.y - G.z + G.w;
    float tol = u_adaptive_tolerance.y;
#if defined(GL_ARB_gpu_shader5) && !defined(FOG_CELLS_FETCH)
    // 2 x 2 pixels a fetch: textureGather's alpha of the footprint around the corner they share, which
    // the colour texture's clamp to edge holds at the image's edge as min(.., edge) does below
    // (components: (x, y + 1), (x + 1, y + 1), (x + 1, y), (x, y))
    vec2 inv_size = 1.0 / vec2(u_image_size);
    for (int dy = 0; dy < STEP; dy += 2) {
        ivec2 py = min(x0.y + dy + ivec2(1, 0), edge.y);              // rows y + 1, y
        vec2 ty = vec2(py - x0.y) * INV_STEP;
        vec2 base = G.x + gy * ty, slope = (gx + gxy * ty) * INV_STEP;
        for (int dx = 0; dx < STEP; dx += 2) {
            ivec2 px = min(x0.x + dx + ivec2(0, 1), edge.x);          // columns x, x + 1
            vec4 g = textureGather(u_color, (vec2(x0 + ivec2(dx, dy)) + 1.0) * inv_size, 3);
            vec2 sx = vec2(px - x0.x);
            vec4 g_lin = vec4(base.x + slope.x * sx, base.y + slope.y * sx.yx);
            refine = refine || any(notEqual(greaterThan(g, vec4(0.0)), bvec4(hit))) ||
                     any(greaterThan(abs(g - g_lin), tol * g));
        }
    }
#else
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
#endif
    out_refine = refine ? 1.0 : 0.0;
}
