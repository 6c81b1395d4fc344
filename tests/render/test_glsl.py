"""fogcore.shader.glsl: the generated fog library, as strings and on the GPU (EGL, llvmpipe) against numpy.

The GPU harness writes N segment origins / ends (float32, relative to a frame origin) into RGBA32F
textures, runs one full-screen fragment pass that evaluates fog_optical_depth, fog_transmittance
(hit and sky), fog_density at the end point, fog_march_transmittance and fog_color per texel into
RGBA32F targets, reads them back and compares with the float64 reference of ``FogDesign``
evaluated at exactly the float32 points the GPU saw (origin + float64(local float32)).

Tolerances asserted (float32 shader vs float64 numpy)::

    |tau_gpu - tau|  <= sum over terms of TAU_REL[code of term i] |tau_i| + TAU_FLOOR
    |f_gpu - f|      <= 2e-4
    |K_gpu - K|      <= 1e-4 * S_K + 1e-7        S_K = sum over terms of |rho_i|

Why: float32 has eps = 6e-8. Every closed form is a short, well-conditioned chain (the float32
versions of fogcore.integrals' stable forms: atan2/artanh of the inverse quadratic, erfc tails, series
near the removable singularities), so each term's relative error is some tens of eps: measured on
these segment sets (fixed seeds), with the floor, at most 4e-6 for every code family (TAU_REL allows
2.5-5x that). Errors add per term, hence a bound per term (a negative sphere cancelling a positive
fog leaves the same absolute error). The floor 1e-6 covers what float32 cannot resolve: a short
piece far from a term's centre loses eps * |distance| in its length (the sphere's core, the
gaussian's tails: 5e-4 relative at tau_i ~ 1e-3, 5e-7 absolute); a tau of 1e-6 moves f by 1e-6.
For f = exp(-tau) the error is f |dtau| <= 1e-5 f tau + 1e-6 plus exp's own rounding, well inside
2e-4. Points within 1e-4 relative of max_distance (where f jumps) are excluded.
"""
from __future__ import annotations

import math
import zlib
from dataclasses import replace

import numpy as np
import pytest

import fogcore
from fogcore.families import FAMILIES
from fogcore.shader import glsl
from fogcore.shader.glsl import GPU_MAX_TILE_STEPS, FogShader, TemplateError

TAU_REL = {   # relative error allowed per term, by code family (measured maximum in the comment)
    "constant": 1e-6,     # 1e-7
    "cosine": 1e-5,       # 2.4e-6
    "height": 1e-5,       # 3.0e-6 (also at tau ~ 1e13)
    "gaussian": 1e-5,     # 3e-8
    "point": 1e-5,        # 4.2e-6 (1.3e-5 with llvmpipe's atan, 2e-5 off: fog_atan2 replaced it)
    "line": 1e-5,         # 3.4e-7
    "segment": 1e-5,      # 1.4e-6
    "sphere": 1e-5,       # 2.2e-7
    "polynomial": 1e-5,   # 3.0e-6
}
TAU_FLOOR = 1e-6
F_ABS = 2e-4
K_REL = 1e-4

VERTEX = """#version 330 core
in vec2 pos;
void main() { gl_Position = vec4(pos, 0.0, 1.0); }
"""

FRAGMENT = """#version 330 core
{library}
uniform sampler2D origins;
uniform sampler2D ends;
uniform int march_steps;
layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
layout(location = 2) out vec4 out2;
void main() {{
    ivec2 ij = ivec2(gl_FragCoord.xy);
    vec3 o = texelFetch(origins, ij, 0).xyz;
    vec3 p = texelFetch(ends, ij, 0).xyz;
    float tau = fog_optical_depth(o, p);
    float truncated = fog_tile_walk_truncated ? 1.0 : 0.0;
    out0 = vec4(tau, fog_transmittance(o, p, true), fog_transmittance(o, p, false), fog_density(p));
    out1 = vec4(march_steps > 0 ? fog_march_transmittance(o, p, true, march_steps) : 0.0, truncated, 0.0, 0.0);
    out2 = vec4(fog_color(p - o), 0.0);
}}
"""

WIDTH = 64


def design_of(terms, **top):
    return fogcore.from_dict({"format": "fogdesign", "version": 1, "terms": terms, **top})


def gpu_eval(ctx, design, origins, ends, t=0.0, origin=None, sun=None, march_steps=0):
    """Run the library on float32 local points; returns a dict of (N,) arrays and the f32 inputs."""
    shader = FogShader.from_design(design)
    origins = np.asarray(origins, dtype=np.float32).reshape(-1, 3)
    ends = np.asarray(ends, dtype=np.float32).reshape(-1, 3)
    n = len(origins)
    rows = -(-n // WIDTH)

    def texture(points):
        data = np.zeros((rows * WIDTH, 4), dtype=np.float32)
        data[:n, :3] = points
        tex = ctx.texture((WIDTH, rows), 4, data.tobytes(), dtype="f4")
        tex.filter = (ctx.NEAREST, ctx.NEAREST)
        return tex

    program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT.format(library=shader.source))
    textures = [texture(origins), texture(ends)]
    targets = [ctx.texture((WIDTH, rows), 4, dtype="f4") for _ in range(3)]
    fbo = ctx.framebuffer(color_attachments=targets)
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4").tobytes())
    vao = ctx.vertex_array(program, [(quad, "2f", "pos")])
    try:
        shader.apply(program, design, t, sun, origin)
        for unit, (name, tex) in enumerate(zip(("origins", "ends"), textures)):
            tex.use(unit)
            program[name].value = unit
        if "march_steps" in program:
            program["march_steps"].value = int(march_steps)
        fbo.use()
        fbo.viewport = (0, 0, WIDTH, rows)
        fbo.clear()
        vao.render(mode=ctx.TRIANGLE_STRIP)
        out = [np.frombuffer(fbo.read(components=4, attachment=i, dtype="f4"), dtype=np.float32)
               .reshape(-1, 4)[:n].astype(np.float64) for i in range(3)]
    finally:
        ctx.detect_framebuffer(0).use()       # moderngl rebinds the last framebuffer when it makes one
        for obj in (vao, quad, fbo, *targets, *textures, program):
            obj.release()
    return {"tau": out[0][:, 0], "f_hit": out[0][:, 1], "f_sky": out[0][:, 2], "rho": out[0][:, 3],
            "march": out[1][:, 0], "truncated": out[1][:, 1], "color": out[2][:, :3],
            "o32": origins.astype(np.float64), "p32": ends.astype(np.float64)}


def per_term(design, t, fn, n):
    """(terms, n) per-term values fn(term, shift) for every enabled term of the design at time t."""
    frame = design.at(t)
    shift = frame.wind.displacement(t)
    rows = [fn(term, term.wind * shift) for term in frame.terms if term.enabled]
    return np.array(rows) if rows else np.zeros((0, n))


def tau_rel(design, t):
    """TAU_REL of every enabled term of the design at time t (the order of per_term)."""
    def code(term):
        record = FAMILIES[term.type].shader
        return "constant" if record.summed else record.code(term).name
    return np.array([TAU_REL[code(term)] for term in design.at(t).terms if term.enabled])


def check_against_numpy(ctx, design, origins, ends, t=0.0, origin=None, density=True, floor=None,
                        density_floor=None):
    """GPU tau / f / K at the float32 local points vs numpy at origin + those points (world).

    ``floor(o, p)``: an extra allowed error of tau per segment (N,), from the world points the GPU saw (f is
    allowed what that error moves exp(-tau) by);
    ``density_floor(p)``: the same for the density at the end points.
    """
    base = np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64)
    got = gpu_eval(ctx, design, origins, ends, t=t, origin=origin)
    o = base + got["o32"]
    p = base + got["p32"]
    tau = design.optical_depth(o, p, t)
    taus = np.abs(per_term(design, t, lambda term, s: term.optical_depth(o - s, p - s), len(o)))
    extra = 0.0 if floor is None else floor(o, p)
    bound = tau_rel(design, t) @ taus + TAU_FLOOR + extra
    err = np.abs(got["tau"] - tau)
    worst = int(np.argmax(err / bound))
    assert np.all(err <= bound), (
        f"tau: worst segment {worst}: gpu {got['tau'][worst]!r} numpy {tau[worst]!r} allowed {bound[worst]!r} "
        f"per term {taus[:, worst]} o {o[worst]} p {p[worst]}")
    assert not got["truncated"].any()
    length = np.linalg.norm(p - o, axis=1)
    keep = np.abs(length - design.at(t).max_distance) > 1e-4 * design.at(t).max_distance
    f = design.transmittance(o, p, t)
    # a tau off by the floor's extra moves f = exp(-max(tau, 0)) by at most as much as tau -+ extra does
    def f_of(x):
        return np.exp(-np.maximum(x, 0.0))
    f_allowed = F_ABS + np.maximum(f_of(tau - extra) - f_of(tau), f_of(tau) - f_of(tau + extra))
    ferr = np.where(keep, np.abs(got["f_hit"] - f) - f_allowed, -1.0)
    worst = int(np.argmax(ferr))
    assert ferr[worst] < 0.0, (f"f: worst segment {worst}: gpu {got['f_hit'][worst]!r} numpy {f[worst]!r} allowed "
                               f"{f_allowed[worst]!r} (tau gpu {got['tau'][worst]!r} numpy {tau[worst]!r}) "
                               f"o {o[worst]} p {p[worst]}")
    if density:
        rho = design.density(p, t)
        rscale = np.abs(per_term(design, t, lambda term, s: term.density(p - s), len(o))).sum(axis=0)
        derr = np.abs(got["rho"] - rho)
        allowed = K_REL * rscale + 1e-7 + (0.0 if density_floor is None else density_floor(p))
        worst = int(np.argmax(derr / allowed))
        assert np.all(derr <= allowed), (
            f"density: worst point {worst}: gpu {got['rho'][worst]!r} numpy {rho[worst]!r} at {p[worst]}")
    return got, tau


# --------------------------------------------------------------------------- segment sets


def segments(rng, n, reach=300.0, eye_spread=20.0, targets=()):
    """Random segments: eyes near 0, ends at random distances / directions, some aimed at targets,
    some degenerate (zero length, axis-aligned, horizontal)."""
    eyes = rng.uniform(-eye_spread, eye_spread, (n, 3))
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    lengths = reach * rng.uniform(0.0, 1.0, n) ** 2
    ends = eyes + dirs * lengths[:, None]
    m = n // 8
    ends[:m] = eyes[:m]                                   # zero length
    ends[m:2 * m, 1] = eyes[m:2 * m, 1]                   # horizontal
    axis = rng.integers(0, 3, m)                          # along a coordinate axis
    ends[2 * m:3 * m] = eyes[2 * m:3 * m]
    ends[2 * m + np.arange(m), axis] += lengths[2 * m:3 * m]
    for j, target in enumerate(targets):                  # through / at a feature
        lo = (3 + j % 5) * m
        sl = slice(lo, lo + m // 2)
        through = np.asarray(target, dtype=np.float64) + rng.normal(scale=0.5, size=(m // 2, 3))
        ends[sl] = eyes[sl] + 2.0 * (through - eyes[sl]) * rng.uniform(0.3, 1.0, (m // 2, 1))
    return eyes, ends


# --------------------------------------------------------------------------- string tests


def sample_design():
    return design_of([
        {"type": "constant", "weight": 0.01},
        {"type": "cosine", "weight": 0.003, "direction": [1, 0, 1], "wavelength": 60.0, "phase": 0.5},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 40.0, "control": [0.8, 0.1, 0.8]},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": [30.0, 20.0],
         "control": [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]], "tiling": "none"},
        {"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.0, "d": 0.05, "wind": 0.0},
        {"type": "line", "weight": 0.02, "point": [0, 0, 0], "direction": [0, 1, 0], "c": 1.0, "d": 0.1},
        {"type": "sphere", "weight": -0.01, "center": [0, 5, 0], "radius": 3.0, "c": 2.0, "d": 0.5},
    ], wind={"velocity": [1.0, 0.0, 0.5]})


def edit_term(design, i, **changes):
    terms = list(design.terms)
    terms[i] = replace(terms[i], **changes)
    return replace(design, terms=tuple(terms))


def test_structure_key_ignores_values():
    design = sample_design()
    key = FogShader.from_design(design).structure_key
    edited = edit_term(design, 0, weight=0.5)
    edited = edit_term(edited, 1, wavelength=7.0, phase=2.0, direction=(0.0, 1.0, 0.0), weight=-1.0)
    edited = edit_term(edited, 2, control=(0.1, 0.9, 0.3), half_width=(3.0,), offset=(5.0,))
    edited = edit_term(edited, 4, center=(1e5, 3.0, 2.0), c=0.2, d=0.0, wind=2.0)
    edited = edit_term(edited, 6, radius=30.0)
    edited = replace(edited, fog_color=(1.0, 0.0, 0.0), max_distance=50.0, sky_distance=20.0,
                     start_distance=3.0, max_opacity=0.5, inscattering=fogcore.Inscattering(),
                     wind=fogcore.Wind(velocity=(0.0, 5.0, 0.0)))
    reordered = replace(design, terms=design.terms[::-1])
    more_constants = replace(design, terms=design.terms + (fogcore.Constant(weight=0.3),))
    for other in (edited, reordered, more_constants):
        assert FogShader.from_design(other).structure_key == key
    assert FogShader.from_design(edited) is FogShader.from_design(design)      # cached per structure
    assert hash(key) == hash(FogShader.from_design(edited).structure_key)


def test_structure_key_changes_with_structure():
    design = sample_design()
    key = FogShader.from_design(design).structure_key
    cosine = fogcore.Cosine(weight=0.01, direction=(0.0, 0.0, 1.0), wavelength=10.0)
    variants = {
        "added": replace(design, terms=design.terms + (cosine,)),
        "removed": replace(design, terms=design.terms[:-1]),
        "disabled": edit_term(design, 4, enabled=False),
        "degree": edit_term(design, 2, control=(0.8, 0.1, 0.5, 0.8)),
        "tiling": edit_term(design, 3, tiling="periodic"),
        "axes": edit_term(design, 2, axes=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)), half_width=(4.0, 4.0),
                          offset=(0.0, 0.0), control=((0.8, 0.1, 0.8), (0.1, 0.2, 0.3))),
        "finite line": edit_term(design, 5, length=10.0),
    }
    keys = {name: FogShader.from_design(d).structure_key for name, d in variants.items()}
    for name, other in keys.items():
        assert other != key, name
    assert len(set(keys.values())) == len(keys)
    assert FogShader.from_design(variants["added"]).source != FogShader.from_design(design).source


def test_template_fills_placeholders_and_fails_loudly():
    assert glsl.render("float {{name}} = {{ value }};", {"name": "x", "value": 1.5}) == "float x = 1.5;"
    with pytest.raises(TemplateError, match="undefined placeholder {{value}}"):
        glsl.render("float {{name}} = {{value}};", {"name": "x"}, "demo.glsl")
    with pytest.raises(TemplateError, match="malformed"):
        glsl.render("float {{name = 1.0;", {"name": "x"})
    with pytest.raises(TemplateError):                       # a shipped template without its values
        glsl._render_file("cosine.glsl", {})


def test_source_is_a_library_with_the_contract_functions():
    shader = FogShader.from_design(sample_design())
    src = shader.source
    assert "#version" not in src and "void main" not in src
    for signature in ("float fog_optical_depth(vec3 o, vec3 p)", "float fog_density(vec3 x)",
                      "float fog_transmittance(vec3 eye, vec3 p, bool hit)",
                      "float fog_march_transmittance(vec3 eye, vec3 p, bool hit, int steps)",
                      "vec3 fog_color(vec3 u)", f"const int FOG_MAX_TILE_STEPS = {GPU_MAX_TILE_STEPS};"):
        assert signature in src
    assert "{{" not in src and "}}" not in src
    assert shader.loop_bounds["polynomial_tile_crossings"] == GPU_MAX_TILE_STEPS
    empty = FogShader.from_design(design_of([]))
    assert "fog_tau_" not in empty.source.split("// ---- the design")[1]


def test_sources_compile_and_apply_sets_what_the_linker_kept(ctx):
    designs = [design_of([]), sample_design(), random_design(np.random.default_rng(5))]
    for design in designs:
        shader = FogShader.from_design(design)
        shader.check_limits(ctx)
        fs = "#version 330 core\n" + shader.source + \
             "\nout vec4 colour;\nvoid main() { colour = vec4(fog_transmittance(vec3(0.0), gl_FragCoord.xyz, true)); }\n"
        program = ctx.program(vertex_shader=VERTEX, fragment_shader=fs)
        values = shader.apply(program, design, 1.0, (0.0, 1.0, 0.0))
        assert "fog_color_rgb" not in program          # optimised out (fog_color unused): skipped
        assert set(values) >= {"fog_constant", "fog_view", "fog_color_rgb", "fog_inscatter", "fog_sun"}
        program.release()


def test_apply_writes_arrays_the_linker_shortened(ctx):
    design = design_of([{"type": "cosine", "weight": 0.01 * (i + 1), "direction": [1, 0, 0], "wavelength": 10.0,
                         "phase": 0.0} for i in range(3)])
    shader = FogShader.from_design(design)
    fs = "#version 330 core\n" + shader.source + \
         "\nout vec4 colour;\nvoid main() { colour = vec4(fog_rho_cosine(0, gl_FragCoord.xyz)); }\n"
    program = ctx.program(vertex_shader=VERTEX, fragment_shader=fs)
    kept = program["fog_cosine"].array_length
    assert kept < 6                                       # only the first term's two vec4 are used
    shader.apply(program, design, 0.0)
    written = np.frombuffer(program["fog_cosine"].read(), dtype=np.float32).reshape(-1, 4)
    np.testing.assert_allclose(written, shader.uniforms(design, 0.0)["fog_cosine"][:kept])
    program.release()


def test_uniforms_refuse_another_structure():
    design = sample_design()
    shader = FogShader.from_design(design)
    with pytest.raises(ValueError, match="structure"):
        shader.uniforms(edit_term(design, 4, enabled=False), 0.0)


# --------------------------------------------------------------------------- GPU vs numpy, per family

WIND = {"velocity": [1.5, -0.2, 0.7], "keys": [{"t": 0.0, "velocity": [1.0, 0.0, 0.5]},
                                               {"t": 3.0, "velocity": [-2.0, 0.3, 1.0]}]}

FAMILY_CASES = {
    "constant": [{"type": "constant", "weight": 0.02}, {"type": "constant", "weight": -0.005}],
    "cosine": [{"type": "cosine", "weight": 0.01, "direction": [1, 0.3, 0.2], "wavelength": 40.0, "phase": 1.0},
               {"type": "cosine", "weight": -0.004, "direction": [0, 0, 1], "wavelength": 3.0, "phase": 0.0},
               {"type": "cosine", "weight": 0.003, "direction": [0, 1, 0], "wavelength": 200.0, "phase": 4.0,
                "wind": 0.0}],
    "height": [{"type": "height", "weight": 0.03, "base": 2.0, "falloff": 0.15},
               {"type": "height", "weight": 0.01, "base": -3.0, "falloff": 0.0, "wind": 0.3},
               {"type": "height", "weight": 0.002, "base": 0.0, "falloff": 0.02}],
    "gaussian": [{"type": "gaussian", "weight": 0.2, "center": [20, 3, -10], "sigma": 6.0},
                 {"type": "gaussian", "weight": 0.5, "center": [-5, 0, 4], "sigma": 0.7, "wind": 0.0},
                 {"type": "gaussian", "weight": 0.01, "center": [100, 10, 50], "sigma": 60.0}],
    "point": [{"type": "point", "weight": 0.3, "center": [15, 2, -5], "c": 1.0, "d": 0.05},
              {"type": "point", "weight": 0.02, "center": [-8, 1, 4], "c": 0.5, "d": 0.0},
              {"type": "point", "weight": 0.5, "center": [0, 5, 30], "c": 0.01, "d": 2.0, "wind": 0.0}],
    "line": [{"type": "line", "weight": 0.05, "point": [5, 0, 3], "direction": [0, 1, 0], "c": 1.0, "d": 0.1},
             {"type": "line", "weight": 0.02, "point": [0, 2, -10], "direction": [1, 0, 0.4], "c": 0.2, "d": 1.0},
             {"type": "line", "weight": 0.01, "point": [0, 0, 0], "direction": [0, 0, 1], "c": 1.0, "d": 0.0}],
    "segment": [{"type": "line", "weight": 0.05, "point": [5, 0, 3], "direction": [0, 1, 0], "length": 20.0,
                 "c": 1.0, "d": 0.1},
                {"type": "line", "weight": 0.03, "point": [-10, 2, 0], "direction": [1, 0, 1], "length": 40.0,
                 "c": 0.1, "d": 0.8, "wind": 0.0}],
    "sphere": [{"type": "sphere", "weight": 0.05, "center": [10, 2, 5], "radius": 8.0, "c": 1.0, "d": 0.5},
               {"type": "sphere", "weight": -0.02, "center": [-15, 0, -5], "radius": 3.0, "c": 2.0, "d": 0.05},
               {"type": "sphere", "weight": 0.1, "center": [0, 10, 25], "radius": 12.0, "c": 0.3, "d": 0.0}],
}


def poly_case(axes, degrees, tiling, rng, half_width=(15.0, 25.0, 12.0)):
    directions = [[1, 0, 0], [0, 0.2, 1], [0.3, 1, 0]][:axes]
    control = rng.uniform(0.0, 1.0, tuple(d + 1 for d in degrees)).tolist()
    return {"type": "polynomial", "weight": 0.02, "axes": directions, "half_width": list(half_width[:axes]),
            "offset": rng.uniform(-10, 10, axes).tolist(), "control": control, "tiling": tiling}


@pytest.mark.parametrize("family", sorted(FAMILY_CASES))
def test_family_matches_numpy(ctx, family):
    rng = np.random.default_rng(zlib.crc32(family.encode()))    # fixed per family (hash(str) changes per run)
    terms = FAMILY_CASES[family]
    design = design_of(terms, wind=WIND, max_distance=2000.0)
    targets = [t.get("center", t.get("point", [0, 0, 0])) for t in terms]
    origins, ends = segments(rng, 2048, targets=targets)
    if family in ("line", "segment"):                     # rays along the line and through its ends
        v = np.array(terms[0]["direction"], dtype=np.float64)
        v /= np.linalg.norm(v)
        frame_shift = design.wind_displacement(2.5) * terms[0].get("wind", 1.0)
        start = np.array(terms[0]["point"]) + frame_shift + rng.normal(scale=0.3, size=(64, 3))
        origins[-64:] = start - 30.0 * v
        ends[-64:] = start + 60.0 * v * rng.uniform(0.1, 1.0, (64, 1))
    check_against_numpy(ctx, design, origins, ends, t=2.5)


def test_sphere_branches(ctx):
    """A^2 = c/d + h^2 - R^2 < 0 (log / artanh form) and > 0 (atan form), rays through, grazing and
    missing the core, ending inside, on and beyond it."""
    rng = np.random.default_rng(3)
    centre, radius = np.array([0.0, 0.0, 20.0]), 6.0
    n = 1024
    origins = rng.uniform(-3, 3, (n, 3))
    side = rng.normal(size=(n, 3))
    side[:, 2] = 0.0
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    ends = centre + side * rng.uniform(0.0, 12.0, (n, 1)) + np.array([0, 0, 1.0]) * rng.uniform(-15, 30, (n, 1))
    u = (ends - origins) / np.linalg.norm(ends - origins, axis=1, keepdims=True)
    q = origins - centre
    h2 = np.einsum("ij,ij->i", q, q) - np.einsum("ij,ij->i", q, u) ** 2
    for c, d in ((0.5, 2.0), (50.0, 0.5)):
        design = design_of([{"type": "sphere", "weight": 0.1, "center": centre.tolist(), "radius": radius,
                             "c": c, "d": d}])
        check_against_numpy(ctx, design, origins, ends)
        log_branch = np.mean(d * (c + d * (h2 - radius ** 2)) < 0)
        assert (log_branch > 0.3) if c / d < radius ** 2 else (log_branch == 0)


ATAN_PASS = """#version 330 core
{forms}
uniform sampler2D args;
out vec4 result;
void main() {{
    vec2 yx = texelFetch(args, ivec2(gl_FragCoord.xy), 0).xy;
    result = vec4(fog_atan2(yx.x, yx.y), 0.0, 0.0, 0.0);
}}
"""


def test_atan2_is_float32_accurate(ctx):
    """fog_atan2 (forms.glsl) within 4 eps32 relative of float64 atan2 on the upper half plane, 1e-6 to 1e6 (the
    builtin atan of llvmpipe, Mesa 22.3, is 2.1e-5 off here: the point, line and sphere forms inherited that)."""
    rng = np.random.default_rng(5)
    n = WIDTH * 64
    yx = np.zeros((n, 4), dtype=np.float32)
    yx[:, 0] = 10.0 ** rng.uniform(-6, 6, n)
    yx[:, 1] = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-6, 6, n)
    yx[:7, :2] = [[0, 1], [0, -1], [1, 0], [1, 1], [1, -1], [1e-3, 1], [1, 1e-3]]
    program = ctx.program(vertex_shader=VERTEX, fragment_shader=ATAN_PASS.format(forms=glsl.template("forms.glsl")))
    args = ctx.texture((WIDTH, 64), 4, yx.tobytes(), dtype="f4")
    target = ctx.texture((WIDTH, 64), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[target])
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4").tobytes())
    vao = ctx.vertex_array(program, [(quad, "2f", "pos")])
    try:
        args.use(0)
        fbo.use()
        vao.render(mode=ctx.TRIANGLE_STRIP)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype=np.float32).reshape(-1, 4).astype(np.float64)
    finally:
        ctx.detect_framebuffer(0).use()
        for obj in (vao, quad, fbo, target, args, program):
            obj.release()
    want = np.arctan2(yx[:, 0].astype(np.float64), yx[:, 1].astype(np.float64))
    rel = np.abs(out[:, 0] - want) / np.where(want == 0.0, 1.0, want)
    assert rel.max() <= 4.0 * np.finfo(np.float32).eps, (rel.max(), yx[np.argmax(rel), :2])


@pytest.mark.parametrize("axes", [1, 2, 3])
@pytest.mark.parametrize("tiling", ["periodic", "none"])
def test_polynomial_matches_numpy(ctx, axes, tiling):
    rng = np.random.default_rng(10 * axes + (tiling == "none"))
    degrees = {1: [(4,), (0,), (7,)], 2: [(3, 2), (1, 4)], 3: [(2, 3, 1)]}[axes]
    terms = [poly_case(axes, d, tiling, rng) for d in degrees]
    terms[-1]["wind"] = 0.5
    design = design_of(terms, wind=WIND, max_distance=2000.0)
    origins, ends = segments(rng, 2048, reach=250.0 if axes > 1 else 2000.0)
    check_against_numpy(ctx, design, origins, ends, t=1.7)


# --------------------------------------------------------------------------- random whole designs


def random_term(rng, kind):
    def vec(scale):
        return rng.uniform(-scale, scale, 3).tolist()

    def unit():
        v = rng.normal(size=3)
        return (v / np.linalg.norm(v)).tolist()

    common = {"wind": float(rng.choice([0.0, 1.0, rng.uniform(0, 2)]))}
    if kind == "constant":
        return {"type": kind, "weight": rng.uniform(0.0, 0.01)}
    if kind == "cosine":
        return {"type": kind, "weight": rng.uniform(-0.005, 0.005), "direction": unit(),
                "wavelength": rng.uniform(5, 80), "phase": rng.uniform(0, 6.3), **common}
    if kind == "height":
        return {"type": kind, "weight": rng.uniform(0.001, 0.03), "base": rng.uniform(-5, 5),
                "falloff": rng.uniform(0, 0.2), **common}     # exponents stay below the GLSL cap of 80
    if kind == "gaussian":
        return {"type": kind, "weight": rng.uniform(-0.05, 0.1), "center": vec(60), "sigma": rng.uniform(1, 20), **common}
    if kind == "point":
        return {"type": kind, "weight": rng.uniform(-0.05, 0.2), "center": vec(60), "c": rng.uniform(0.2, 2),
                "d": float(rng.choice([0.0, rng.uniform(0.01, 1)])), **common}
    if kind == "line":
        term = {"type": kind, "weight": rng.uniform(-0.02, 0.05), "point": vec(60), "direction": unit(),
                "c": rng.uniform(0.2, 2), "d": rng.uniform(0, 1), **common}
        if rng.uniform() < 0.5:
            term["length"] = rng.uniform(5, 60)
        return term
    if kind == "sphere":
        return {"type": kind, "weight": rng.uniform(-0.05, 0.1), "center": vec(60), "radius": rng.uniform(1, 20),
                "c": rng.uniform(0.2, 2), "d": rng.uniform(0, 1), **common}
    axes = int(rng.integers(1, 4))
    degrees = tuple(int(d) for d in rng.integers(0, 5 if axes < 3 else 3, axes))
    term = poly_case(axes, degrees, str(rng.choice(["periodic", "none"])), rng,
                     half_width=tuple(rng.uniform(10, 40, 3)))
    term["weight"] = rng.uniform(-0.01, 0.03)
    return {**term, **common}


KINDS = ["constant", "cosine", "height", "gaussian", "point", "line", "sphere", "polynomial"]


def random_design(rng, n_terms=12, **top):
    kinds = KINDS + list(rng.choice(KINDS, max(n_terms - len(KINDS), 0)))
    terms = [random_term(rng, k) for k in kinds]
    tracks = [{"target": "/terms/1/weight", "interpolation": "smooth",
               "keys": [{"t": 0.0, "value": 0.0}, {"t": 4.0, "value": 0.01}]},
              {"target": "/terms/4/center", "interpolation": "linear",
               "keys": [{"t": 0.0, "value": terms[4]["center"]}, {"t": 5.0, "value": [0.0, 1.0, 2.0]}]},
              {"target": "/terms/7/control", "interpolation": "linear",
               "keys": [{"t": 0.0, "value": terms[7]["control"]},
                        {"t": 2.0, "value": np.asarray(terms[7]["control"])[::-1].tolist()}]}]
    return design_of(terms, wind=WIND, max_distance=float(rng.uniform(150, 400)),
                     start_distance=float(rng.uniform(0, 5)), max_opacity=float(rng.uniform(0.8, 1.0)),
                     animation={"duration": 6.0, "loop": True, "tracks": tracks}, **top)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_designs_match_numpy(ctx, seed):
    rng = np.random.default_rng(seed)
    design = random_design(rng)
    t = float(rng.uniform(0.5, 9.0))
    targets = [term.center for term in design.at(t).terms if hasattr(term, "center")]
    origins, ends = segments(rng, 2048, reach=280.0, targets=targets)
    check_against_numpy(ctx, design, origins, ends, t=t)


def test_huge_coordinates_stay_accurate_relative_to_the_eye(ctx):
    """A design at x ~ 1e5 seen from an eye there: the CPU subtracts the eye (float64) from centres,
    offsets and phases; the GPU works on eye-relative points."""
    rng = np.random.default_rng(7)
    far = np.array([1.0e5, 40.0, -2.5e5])
    design = random_design(rng)
    moved = []
    for term in design.terms:
        changes = {}
        for field in ("center", "point"):
            if hasattr(term, field):
                changes[field] = tuple(np.asarray(getattr(term, field)) + far)
        if term.type == "polynomial":
            axes = np.atleast_2d(term.axes)
            changes["offset"] = tuple(np.asarray(term.offset) + axes @ far)
        if term.type == "height":
            changes["base"] = term.base + far[1]
        if term.type == "cosine":
            changes["phase"] = term.phase - 2 * math.pi / term.wavelength * float(np.dot(term.direction, far))
        moved.append(replace(term, **changes))
    design = replace(design, terms=tuple(moved), animation=None)
    origins, ends = segments(rng, 2048, reach=280.0, targets=[np.asarray(getattr(t, "center", far)) - far
                                                             for t in design.terms])
    eye = far + np.array([3.0, 2.0, -1.0])
    check_against_numpy(ctx, design, origins - (eye - far), ends - (eye - far), t=1.2, origin=eye)


# --------------------------------------------------------------------------- the pixel's f and colour


def test_transmittance_rules_and_sky(ctx):
    rng = np.random.default_rng(11)
    terms = [{"type": "constant", "weight": 0.01}, {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.1}]
    origins, ends = segments(rng, 1024, reach=500.0)
    for top in ({"start_distance": 15.0, "max_distance": 300.0, "max_opacity": 0.9, "sky_distance": 250.0},
                {"max_distance": 200.0, "sky_distance": None},
                {"sky_distance": 350.0, "max_distance": 300.0}):
        design = design_of(terms, **top)
        got = gpu_eval(ctx, design, origins, ends)
        o, p = got["o32"], got["p32"]
        L = np.linalg.norm(p - o, axis=1)
        keep = np.abs(L - design.max_distance) > 1e-3
        f = design.transmittance(o, p)
        np.testing.assert_array_less(np.abs(got["f_hit"] - f)[keep], F_ABS)
        live = L > 0
        if design.sky_distance is None:
            np.testing.assert_allclose(got["f_sky"], 1.0 - design.max_opacity, atol=1e-7)
        else:
            u = (p - o)[live] / L[live, None]
            f_sky = design.transmittance(o[live], o[live] + design.sky_distance * u)
            np.testing.assert_array_less(np.abs(got["f_sky"][live] - f_sky), F_ABS)


def test_fog_color_matches_numpy(ctx):
    rng = np.random.default_rng(12)
    design = design_of([{"type": "constant", "weight": 0.01}], fog_color=[0.6, 0.7, 0.8],
                       inscattering={"color": [1.0, 0.8, 0.5], "strength": 0.7, "exponent": 6.0})
    origins, ends = segments(rng, 256)
    ends[:32] = origins[:32] + rng.normal(size=(32, 3))
    sun = (0.3, 0.5, -0.8)
    got = gpu_eval(ctx, design, origins, ends, sun=sun)
    d = got["p32"] - got["o32"]
    live = np.linalg.norm(d, axis=1) > 0
    u = d[live] / np.linalg.norm(d[live], axis=1, keepdims=True)
    np.testing.assert_allclose(got["color"][live], design.fog_color_along(u, sun), atol=2e-6)
    no_sun = gpu_eval(ctx, design, origins[:16], ends[:16] + 1.0)
    np.testing.assert_allclose(no_sun["color"], np.tile([0.6, 0.7, 0.8], (16, 1)), atol=1e-7)


# --------------------------------------------------------------------------- loop bound


def walking_design(half_width=1.0):
    rng = np.random.default_rng(4)
    return design_of([{"type": "polynomial", "weight": 0.05, "axes": [[1, 0, 0], [0, 0, 1]],
                       "half_width": [half_width, 50.0], "control": rng.uniform(0.2, 1.0, (4, 3)).tolist()}],
                     max_distance=1e4)


def test_tile_walk_bound_exact_up_to_the_max_then_tile_mean(ctx):
    """A segment crossing exactly GPU_MAX_TILE_STEPS boundaries is exact; with more, its first
    GPU_MAX_TILE_STEPS + 1 pieces are exact (up to crossing GPU_MAX_TILE_STEPS + 1), the rest is
    length * tile mean, and fog_tile_walk_truncated is set."""
    design = walking_design()
    term = design.terms[0]
    n = GPU_MAX_TILE_STEPS
    # along x from q = 0.5: crossings at x = 1 + 2 j (q_x = x, half_width 1), z stays in one tile
    o = np.array([[0.5, 0.0, 0.0]] * 4)
    ends_x = np.array([2.0 * n - 0.5,          # n crossings (last at 2n - 1): exact
                       2.0 * n - 1.5,          # n - 1 crossings
                       2.0 * n + 1.5,          # n + 1: truncated after the n-th
                       2.0 * n + 40.3])        # many more
    p = o.copy()
    p[:, 0] = ends_x
    got = gpu_eval(ctx, design, o, p)
    exact = design.optical_depth(o, p)
    np.testing.assert_allclose(got["tau"][:2], exact[:2], rtol=2e-5)
    np.testing.assert_array_equal(got["truncated"], [0, 0, 1, 1])
    last = np.array([2.0 * n + 1.0, 0.0, 0.0])            # crossing n + 1, where the walk stops
    walked = design.optical_depth(o[2:], np.tile(last, (2, 1)))
    remainder = (ends_x[2:] - last[0]) * term.weight * term.control_array.mean()
    np.testing.assert_allclose(got["tau"][2:], walked + remainder, rtol=2e-5)
    assert FogShader.from_design(design).loop_bounds["walking_polynomials"] == 1


# --------------------------------------------------------------------------- ray marching


def test_march_converges_to_the_closed_form(ctx):
    rng = np.random.default_rng(21)
    design = random_design(rng, n_terms=10)
    design = replace(design, animation=None)
    origins, ends = segments(rng, 512, reach=200.0)
    closed = gpu_eval(ctx, design, origins, ends)["f_hit"]
    errors = []
    for steps in (8, 32, 128, 1024):
        march = gpu_eval(ctx, design, origins, ends, march_steps=steps)["march"]
        errors.append(float(np.abs(march - closed).max()))
    assert errors[0] > errors[1] > errors[2] > errors[3]
    assert errors[3] < 2e-3
