// The adaptive method's refinement pass: one quad per run of refined cells along a row (an instance),
// covering the pixels [x0, x0 + 2^shift) on each axis of its cells (cut by the image's edge); the
// fragment shader is the pixel method's composite (FOG_INLINE), which reads only gl_FragCoord.
in vec3 in_run;             // (i, j, n): the run's first cell and its number of cells along x


void main() {
    ivec2 cell = ivec2(in_run.xy);
    ivec2 x0 = cell << FOG_LATTICE_SHIFT;
    ivec2 x1 = min(x0 + ivec2(int(in_run.z), 1) * (1 << FOG_LATTICE_SHIFT), u_image_size);
    // two triangles: vertices 0 1 2, 2 1 3 of the corners (0, 0), (1, 0), (0, 1), (1, 1)
    const int ORDER[6] = int[6](0, 1, 2, 2, 1, 3);
    int v = ORDER[gl_VertexID];
    vec2 corner = vec2(float(v & 1), float(v >> 1));
    vec2 p = mix(vec2(x0), vec2(x1), corner) / vec2(u_image_size);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
