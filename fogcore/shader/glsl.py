"""GLSL for a fog design: the closed-form optical depth of :mod:`fogcore.integrals`, in float32.

The GLSL emitter of :mod:`fogcore.shader`: it writes the code and the uniforms of a
:class:`~fogcore.shader.description.ShaderDescription` (which code families, their
uniform layout, their packed values at t relative to an origin) as GLSL 330 text.

The code is generated from the design's *structure* (which families, how many
terms of each, the polynomials' axes / degrees / tiling, finite or infinite
lines); every *value* (weights, centres, wavelengths, control values, wind,
colours, distances) is a uniform, so an edit or an animation frame never
recompiles (the pygfx pattern: structure in templates, values in uniforms).

Usage (the renderer's side)::

    shader = FogShader.from_design(design)           # cached per structure key
    program = ctx.program(..., fragment_shader=header + shader.source + pass_code)
    shader.apply(program, design, t, sun_direction, origin=eye)   # once per frame

``shader.source`` is GLSL 330 core *library* code (no ``#version``, no
``main``) defining::

    float fog_optical_depth(vec3 o, vec3 p)       // closed-form tau, wind applied
    float fog_density(vec3 x)                     // K(x), 1/length
    float fog_transmittance(vec3 eye, vec3 p, bool hit)
    float fog_march_transmittance(vec3 eye, vec3 p, bool hit, int steps)
    vec3  fog_color(vec3 u)                       // C_fog(u), in-scattering towards fog_sun
    bool  fog_tile_walk_truncated                 // set by fog_optical_depth, see GPU_MAX_TILE_STEPS

**Coordinates.** Every position given to these functions is relative to the
frame origin passed to :meth:`FogShader.uniforms` (``origin``, default the
world origin): world = origin + local. The CPU subtracts the origin from the
centres, offsets and phases in float64, so with ``origin = eye`` and
eye-relative points the GPU only ever sees small numbers (coordinates of 1e5
stay accurate); cosine phases are reduced modulo 2 pi on the CPU.

**Templates** are the ``fogcore/shader/templates/glsl/*.glsl`` files shipped as package data,
one per code family (a family record's ``shader`` names them); ``{{name}}`` placeholders are filled by :func:`render`,
which raises :class:`TemplateError` on any placeholder it is not given.

**Loop bounds.** Only the 2- and 3-axis *periodic* polynomial loops per pixel:
it walks the segment's tile crossings in arc-length order and integrates each
piece exactly (Gauss-Legendre). A segment that crosses at most
:data:`GPU_MAX_TILE_STEPS` tile boundaries (all axes together) is integrated
exactly. One that crosses more has its first ``GPU_MAX_TILE_STEPS + 1`` pieces
integrated exactly (up to its crossing number ``GPU_MAX_TILE_STEPS + 1``) and
the rest as its length times the tile mean (the mean of the control values,
exact over whole tiles, an approximation over the last partial ones), and the
GLSL global ``fog_tile_walk_truncated`` is set, so a renderer can flag the
pixel. With the default 64 and a half_width C, a ray along one axis is exact
up to about 128 C scene units of length. (The numpy reference raises beyond its own, larger bound.) The
1-axis polynomial counts whole periods and never loops; ``none`` tiling clips
to the box and never loops. :func:`fog_march_transmittance` caps its steps at
:data:`GPU_MAX_MARCH_STEPS`. A 2- or 3-axis polynomial of more than 64 control values
(``fogcore.families.polynomial.SCALED_BERNSTEIN_ABOVE``) evaluates itself in loops of constant count
over its Bernstein values (:func:`_bernstein_loops`), smaller ones as one unrolled Horner expression;
llvmpipe ends an invocation after 65,535 loop iterations in all, silently, so only the first axis is a loop
(the others are written out): at most 17 x 25 nodes x 65 pieces = 27,625 iterations per tau.

**Cost** (llvmpipe, Mesa 22.3, 2 cores). llvmpipe executes both sides of
every ``if``, even on a uniform condition, and runs a loop until its slowest
lane is done, so the templates use selects and as few transcendental calls as
possible over all their branches (point / line pieces one inversesqrt each and
an atan that is a polynomial, ``fog_atan2``, since llvmpipe's own is 2e-5 off;
the sphere two sqrts, that atan and one log per exterior piece, the gaussian
four exps, the cosine one cos and one sin, the height two exps, polynomials none). With
the bundled 16-term ``scenes/mix16.json`` a full-screen ``fog_transmittance``
pass at 1280x720 measured about 35 ms (best of 9); per term roughly 1.5 ms
(cosine, 1-axis polynomial, height), 2-2.5 ms (point, infinite line), 3-4 ms
(finite line, sphere, gaussian, 2-axis periodic polynomial). Since then the
sphere takes 4 divisions instead of 9 and the tile walk none per step; a fog
pass of mix16 at 512x512 (262,144 texels) costs about 12 ms, per term (removed
one at a time, interleaved): 2-axis periodic polynomial 1.5, finite line 2.1,
gaussian 1.6, infinite line, height, point 1.1-1.4, 1-axis polynomial 0.8-1,
sphere 0.6-0.8, cosine 0.4-1. A division costs about a third of an exp on
llvmpipe, and the transcendental calls (about 24 for mix16) are most of it.

**Uniforms** are in the default block, ``fog_<name>`` for the description's globals and
arrays: ``uniform_vec4_count`` vec4 slots, 5 global ones plus, per term, its family's rows
(cosine 2, height 1, gaussian 2, point 2, line 3, finite line 3, sphere 2, polynomial
``axes + 1 + ceil(n / 4)``, n = number of control values, twice that for 1 axis). :meth:`FogShader.check_limits`
compares with ``GL_MAX_FRAGMENT_UNIFORM_COMPONENTS`` (16384 on llvmpipe,
1024 guaranteed by GL 3.3).
"""
from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources

import numpy as np

from ..families.polynomial import bernstein_rows, coefficient_count, quadrature_nodes, slice_rows
from .description import GLOBALS, GPU_MAX_MARCH_STEPS, GPU_MAX_TILE_STEPS, ShaderDescription, structure_key

__all__ = [
    "FogShader", "TemplateError", "render", "template", "structure_key",
    "GPU_MAX_TILE_STEPS", "GPU_MAX_MARCH_STEPS", "write_uniforms",
]

#: Bumped whenever a template changes what the generated code means (part of the structure key).
TEMPLATE_VERSION = 6


# --------------------------------------------------------------------------- templates


class TemplateError(ValueError):
    """A template names a placeholder it was not given (or is malformed)."""


_PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}\}")


@lru_cache(maxsize=None)
def template(name: str) -> str:
    """The text of ``fogcore/shader/templates/glsl/<name>`` shipped with the package."""
    return resources.files(__package__).joinpath("templates", "glsl", name).read_text(encoding="utf-8")


def render(text: str, values: dict, name: str = "<template>") -> str:
    """Fill every ``{{key}}`` of ``text`` from ``values``; a missing key raises :class:`TemplateError`.

    Values are inserted with ``str``; keys of ``values`` the template does not use are allowed.
    """
    stripped = _PLACEHOLDER.sub("", text)
    if "{{" in stripped or "}}" in stripped:
        raise TemplateError(f"{name}: malformed placeholder near {stripped[stripped.find('{{'):][:40]!r}")

    def substitute(match: re.Match) -> str:
        key = match.group(1)
        if key not in values:
            raise TemplateError(f"{name}: undefined placeholder {{{{{key}}}}}")
        return str(values[key])

    return _PLACEHOLDER.sub(substitute, text)


def _render_file(name: str, values: dict) -> str:
    return render(template(name), values, name)


def _horner(shape: tuple, index, variables: list[str]) -> str:
    """Nested Horner expression of a tensor power-basis polynomial; ``index`` maps flat i -> GLSL ref."""

    def build(axis: int, prefix: tuple) -> str:
        n = shape[axis]
        if axis == len(shape) - 1:
            parts = [index(int(np.ravel_multi_index(prefix + (j,), shape))) for j in range(n)]
        else:
            parts = [build(axis + 1, prefix + (j,)) for j in range(n)]
        expr = parts[-1]
        for part in reversed(parts[:-1]):
            expr = f"{part} + {variables[axis]} * ({expr})"
        return expr

    return build(0, ())


def _bernstein_loops(shape: tuple, coeff_index: int, comps: str) -> str:
    """GLSL statements returning w B(r) from the scaled Bernstein values d (rows from ``coeff_index`` on,
    fogcore.families.polynomial.bernstein_rows) as a loop over the first axis.

    Per axis, with t = (r + 1) / 2 and u = 1 - t, B = sum_i d_i t^i u^(n - i) by the recurrence
    ``acc = acc t + d_i U; U *= u`` from i = n down to 0: every factor lies in [0, 1] and every term
    is a basis weight, so float32 is off by about 3 n eps32 times the values' size (the power basis
    was off by eps32 S_n per axis multiplied, 450^3 eps32 at 3 axes of degree 16). The values are
    four per row in tensor order, each slice of the first axis from a new row
    (fogcore.families.polynomial.slice_rows). Only the first axis is a loop (llvmpipe ends an
    invocation after 65,535 loop iterations in all); each slice is written out, read at constant
    components. Code length grows with one slice's values, not with all of them: an unrolled form
    made llvmpipe's first draw take minutes at 3 axes, degree 16."""
    k = len(shape)
    pad = "    "
    lines = [f"{pad}vec{k} t = 0.5 * (r + 1.0);", f"{pad}vec{k} u = 1.0 - t;"]
    for axis in range(1, k):        # U<axis>_<i> = u^(n - 1 - i) along the axes read written out
        c, n = comps[axis], shape[axis]
        lines.append(f"{pad}float U{axis}_{n - 1} = 1.0;")
        lines += [f"{pad}float U{axis}_{i} = U{axis}_{i + 1} * u.{c};" for i in range(n - 2, -1, -1)]
    lines += [f"{pad}float acc = 0.0;", f"{pad}float U0 = 1.0;",
              f"{pad}for (int i0 = 0; i0 < {shape[0]}; ++i0) {{",
              f"{pad * 2}int h = {coeff_index} + ({shape[0] - 1} - i0) * {slice_rows(shape)};"]

    def value(flat: int) -> str:
        return f"fog_poly[h + {flat // 4}].{'xyzw'[flat % 4]}"

    def along(axis: int, prefix: int, out: str) -> list:
        """The recurrence along ``axis`` (1 or 2) of the slice's values from flat index ``prefix`` on."""
        n, c = shape[axis], comps[axis]
        body = [f"{pad * 2}float {out} = 0.0;"]
        for i in range(n - 1, -1, -1):
            if axis == k - 1:
                term = value(prefix + i)
            else:
                inner = f"{out}_{i}"
                body += along(axis + 1, (prefix + i) * shape[axis + 1], inner)
                term = inner
            body.append(f"{pad * 2}{out} = {out} * t.{c} + {term} * U{axis}_{i};")
        return body

    lines += along(1, 0, "s1")
    lines += [f"{pad * 2}acc = acc * t.x + s1 * U0;", f"{pad * 2}U0 *= u.x;", f"{pad}}}", f"{pad}return acc;"]
    return "\n".join(lines)


# --------------------------------------------------------------------------- the shader


class FogShader:
    """The generated GLSL of one design structure, and the per-frame uniforms of any design of it.

    Build with :meth:`from_design` (cached by :attr:`structure_key`). Attributes:

    * ``description``: the :class:`~fogcore.shader.description.ShaderDescription` it writes;
    * ``structure_key``: hashable: ``("glsl", TEMPLATE_VERSION)`` and the description's
      :func:`~fogcore.shader.description.structure_key`;
    * ``source``: the GLSL library (no ``#version``, no ``main``);
    * ``loop_bounds``: the GPU loop bounds (see the module docstring);
    * ``uniform_vec4_count`` / ``uniform_components``: the default-block uniform storage it needs.
    """

    def __init__(self, description: ShaderDescription):
        self.description = description
        self.structure_key = ("glsl", TEMPLATE_VERSION) + description.key
        self.max_tile_steps = description.max_tile_steps
        self.counts = description.counts
        self.loop_bounds = description.loop_bounds
        self.uniform_vec4_count = description.uniform_vec4_count
        self.uniform_components = 4 * self.uniform_vec4_count
        self.source = self._generate()

    @classmethod
    def from_design(cls, design, max_tile_steps: int = GPU_MAX_TILE_STEPS) -> "FogShader":
        """The shader for ``design``'s structure (one instance per structure key)."""
        return _shader_for_key(structure_key(design, max_tile_steps))

    # ----------------------------------------------------------------- code

    def _generate(self) -> str:
        description = self.description
        blocks, tau_sum, density_sum, node_counts = [], [], [], set()
        structure, signatures = [], []
        for use in description.codes:
            code = use.code
            if code.per_term:
                blocks.append(_PER_TERM_CODE[code.name](self, use, node_counts))
                for slot in use.slots:
                    tau_sum.append(f"    tau += fog_tau_{code.array_name}{slot.index}(o, p, u, L);")
                    density_sum.append(f"    k += fog_rho_{code.array_name}{slot.index}(x);")
                    signatures.append(slot.signature)
                continue
            structure.append(f"{use.count} {code.name}")
            values = {"vec4_count": description.arrays[code.array_name]}
            blocks.append("\n".join(_render_file(f"{name}.glsl", values) for name in code.templates_of()))
            for slot in use.slots:
                tau_sum.append(f"    tau += fog_tau_{code.name}({slot.index}, o, p, u, L);")
                density_sum.append(f"    k += fog_rho_{code.name}({slot.index}, x);")
        structure = ", ".join(structure) or "no families"
        if signatures:
            structure += ", polynomials " + " ".join(
                f"{'x'.join(str(n - 1) for n in shape)}/{tiling}" for shape, tiling in signatures)
        return _render_file("library.glsl", {
            "structure": structure + " (+ constants)",
            "max_tile_steps": self.max_tile_steps,
            "max_march_steps": description.max_march_steps,
            "forms": template("forms.glsl"),
            "gauss_legendre": _gauss_legendre_constants(sorted(node_counts)),
            "families": "\n".join(blocks),
            "tau_sum": "\n".join(tau_sum) or "    // (no terms besides constants)",
            "density_sum": "\n".join(density_sum) or "    // (no terms besides constants)",
        })

    # ----------------------------------------------------------------- per-frame values

    def uniforms(self, design, t: float = 0.0, sun_direction=None, origin=None) -> dict:
        """Uniform name -> value for ``design`` at time ``t`` (seconds).

        ``design`` must have this shader's structure (at time ``t``, after its animation tracks;
        otherwise ValueError: build another shader). ``sun_direction`` points towards the sun
        (normalised here; None: no in-scattering glow). ``origin`` (3,) is the frame origin
        the GLSL positions are relative to (default (0, 0, 0)). Values are Python floats, tuples,
        or float32 arrays of shape (n, 4) for the ``vec4`` arrays.
        """
        values = self.description.frame(design, t, sun_direction, origin)
        out = {f"fog_{name}": getattr(values, name) for name in GLOBALS}
        for name, rows in values.arrays.items():
            out[f"fog_{name}"] = rows.astype(np.float32)
        return out

    def apply(self, program, design, t: float = 0.0, sun_direction=None, origin=None) -> dict:
        """Set every uniform of :meth:`uniforms` that ``program`` kept; returns the dict.

        Names the compiler optimised out are skipped; arrays it shortened (unused trailing
        elements) are written up to the length it kept.
        """
        values = self.uniforms(design, t, sun_direction, origin)
        write_uniforms(program, values)
        return values

    def check_limits(self, ctx) -> None:
        """Raise ValueError if the uniforms exceed ``ctx``'s GL_MAX_FRAGMENT_UNIFORM_COMPONENTS."""
        limit = int(ctx.info["GL_MAX_FRAGMENT_UNIFORM_COMPONENTS"])
        if self.uniform_components > limit:
            raise ValueError(f"the fog needs {self.uniform_components} uniform components, the GL "
                             f"allows {limit} per fragment shader: use fewer or smaller terms")

    def __repr__(self) -> str:
        return f"FogShader({self.counts})"


def write_uniforms(program, values: dict) -> None:
    """Set the uniforms in ``values`` (as :meth:`FogShader.uniforms` returns them) that ``program``
    (a moderngl program) kept: names the compiler optimised out are skipped, arrays it shortened
    (unused trailing elements) are written up to the length it kept. The one writer of these
    uniforms: :meth:`FogShader.apply` and the renderer (``fogcore.render.programs``) both use it."""
    for name, value in values.items():
        member = program.get(name, None)
        if member is None:
            continue
        if isinstance(value, np.ndarray):
            kept = member.array_length * member.dimension
            member.write(np.ascontiguousarray(value, dtype=np.float32).ravel()[:kept].tobytes())
        else:
            member.value = value


@lru_cache(maxsize=64)
def _shader_for_key(key: tuple) -> FogShader:
    return FogShader(ShaderDescription.for_key(key))


# --------------------------------------------------------------------------- per-term code: polynomials


def _poly_code(shader: FogShader, use, node_counts: set) -> str:
    """The ``fog_poly`` array and one code block per polynomial (rows: fogcore.families.polynomial)."""
    array = shader.description.arrays[use.code.array_name]
    parts = [f"// ---- polynomials: {use.count} terms, data in fog_poly ----\n"
             f"uniform vec4 fog_poly[{array}];\n"]
    for slot in use.slots:
        shape, tiling = slot.signature
        if len(shape) > 1:
            node_counts.add(quadrature_nodes(shape))
        parts.append(_poly_block(slot, use.code.templates_of(slot.signature)))
    return "\n".join(parts)


def _poly_block(slot, templates) -> str:
    shape, tiling = slot.signature
    k = len(shape)
    coeff_index = slot.base + k + 1

    def ref(i: int) -> str:
        return f"fog_poly[{coeff_index + i // 4}].{'xyzw'[i % 4]}"

    values = {"id": slot.index, "h": slot.base, "mean_index": slot.base + k,
              "degree": shape[0] - 1, "tiling": tiling}
    if k == 1:
        n_coeff = coefficient_count(shape) // 2
        values["value_body"] = f"    return {_horner(shape, ref, ['r'])};"
        g = [ref(n_coeff + j) for j in range(n_coeff)]
        lines = [f"    float T = {g[-1]};", "    float R = T;"]
        for gj in reversed(g[:-1]):
            lines.append(f"    T = {gj} + rb * T;")
            lines.append("    R = T + ra * R;")
        lines.append("    return R;")
        values["mean_body"] = "\n".join(lines)
    else:
        vec = f"vec{k}"
        comps = "xyz"[:k]
        rows = [f"fog_poly[{slot.base + j}]" for j in range(k)]
        values.update({
            "axes": k, "vec": vec, "bvec": f"bvec{k}", "nodes": quadrature_nodes(shape),
            "degrees": "x".join(str(n - 1) for n in shape),
            "line_degree": sum(shape) - k,
            "q_expr": f"{vec}(" + ", ".join(f"dot({r}.xyz, x) - {r}.w" for r in rows) + ")",
            "slope_expr": f"{vec}(" + ", ".join(f"dot({r}.xyz, u)" for r in rows) + ")",
            "value_body": (_bernstein_loops(shape, coeff_index, comps) if bernstein_rows(shape) else
                           f"    return {_horner(shape, ref, [f'r.{c}' for c in comps])};"),
            "advance": _advance_code(comps),
        })
    return "\n".join(_render_file(f"{name}.glsl", values) for name in templates)


#: Code families with one block per term, by name: the function that writes their GLSL.
_PER_TERM_CODE = {"polynomial": _poly_code}


def _advance_code(comps: str) -> str:
    """GLSL statements stepping over the nearest tile edge (ties: first axis first)."""
    def step(c: str) -> str:
        return (f"boundary.{c} += 2.0 * dir.{c}; "
                f"s_next.{c} = (boundary.{c} - q0.{c}) * inv_slope.{c};")
    pad = " " * 8
    if len(comps) == 2:
        return (f"{pad}if (s_next.x <= s_next.y) {{ {step('x')} }}\n"
                f"{pad}else {{ {step('y')} }}")
    return (f"{pad}if (s_next.x <= s_next.y && s_next.x <= s_next.z) {{ {step('x')} }}\n"
            f"{pad}else if (s_next.y <= s_next.z) {{ {step('y')} }}\n"
            f"{pad}else {{ {step('z')} }}")


def _gauss_legendre_constants(counts) -> str:
    """GLSL const arrays of Gauss-Legendre nodes / weights on [0, 1] (weights sum to 1)."""
    lines = []
    for m in counts:
        x, w = np.polynomial.legendre.leggauss(m)
        xs = ", ".join(f"{v:.9e}" for v in 0.5 * (x + 1.0))
        ws = ", ".join(f"{v:.9e}" for v in 0.5 * w)
        lines.append(f"const float FOG_GL{m}_X[{m}] = float[{m}]({xs});")
        lines.append(f"const float FOG_GL{m}_W[{m}] = float[{m}]({ws});")
    return "\n".join(lines)
