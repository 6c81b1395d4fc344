"""GLSL for a fog design: the closed-form optical depth of :mod:`fogcore.integrals`, in float32.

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

**Templates** are the ``fogcore/glsl/*.glsl`` files shipped as package data,
one per term family; ``{{name}}`` placeholders are filled by :func:`render`,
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
:data:`GPU_MAX_MARCH_STEPS`.

**Cost** (llvmpipe, Mesa 22.3, 2 cores). llvmpipe executes both sides of
every ``if``, even on a uniform condition, and runs a loop until its slowest
lane is done, so the templates use selects and as few transcendental calls as
possible over all their branches (point / line pieces one atan each, the
sphere one atan and one log for both exterior pieces, the gaussian four exps,
the cosine one cos and one sin, the height two exps, polynomials none). With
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

**Uniforms** are in the default block: ``uniform_vec4_count`` vec4 slots,
5 global ones plus, per term, cosine 2, height 1, gaussian 2, point 2, line 3,
finite line 3, sphere 2, polynomial ``axes + 1 + ceil(n / 4)`` (n = number of
control values, twice that for 1 axis). :meth:`FogShader.check_limits`
compares with ``GL_MAX_FRAGMENT_UNIFORM_COMPONENTS`` (16384 on llvmpipe,
1024 guaranteed by GL 3.3).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from . import bernstein

__all__ = [
    "FogShader", "TemplateError", "render", "template", "structure_key",
    "GPU_MAX_TILE_STEPS", "GPU_MAX_MARCH_STEPS", "FAMILIES", "write_uniforms",
]

#: Tile boundaries (all axes together) a segment may cross and still be integrated exactly by a 2- or
#: 3-axis periodic polynomial term; beyond, the part after crossing GPU_MAX_TILE_STEPS + 1 is
#: integrated as length * tile mean and ``fog_tile_walk_truncated`` is set.
GPU_MAX_TILE_STEPS = 64

#: Most steps ``fog_march_transmittance`` takes (its ``steps`` argument is clamped to [1, this]).
GPU_MAX_MARCH_STEPS = 1024

#: Bumped whenever a template changes what the generated code means (part of the structure key).
TEMPLATE_VERSION = 2

#: Families of non-polynomial terms, in the fixed order of the generated sum; ``segment`` is a
#: ``line`` with a ``length``. Constants are summed into one uniform and generate no code.
FAMILIES = ("cosine", "height", "gaussian", "point", "line", "segment", "sphere")

_VEC4_PER_TERM = {"cosine": 2, "height": 1, "gaussian": 2, "point": 2, "line": 3, "segment": 3, "sphere": 2}

#: Uniforms every library declares besides the family arrays (each takes one vec4 slot at most).
_GLOBAL_UNIFORMS = ("fog_constant", "fog_view", "fog_color_rgb", "fog_inscatter", "fog_sun")


# --------------------------------------------------------------------------- templates


class TemplateError(ValueError):
    """A template names a placeholder it was not given (or is malformed)."""


_PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z_][A-Za-z0-9_]*)\s*\}\}")


@lru_cache(maxsize=None)
def template(name: str) -> str:
    """The text of ``fogcore/glsl/<name>`` shipped with the package."""
    return resources.files(__package__).joinpath("glsl", name).read_text(encoding="utf-8")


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


# --------------------------------------------------------------------------- structure


def _family(term) -> str | None:
    """The code family of an enabled term; None for constants (summed into ``fog_constant``)."""
    if term.type == "constant":
        return None
    if term.type == "line":
        return "segment" if term.length is not None else "line"
    if term.type == "polynomial":
        return "polynomial"
    if term.type in _VEC4_PER_TERM:
        return term.type
    raise ValueError(f"no GLSL for term type {term.type!r}")


def _poly_signature(term) -> tuple:
    """(control shape, tiling): everything about a polynomial that changes its code."""
    shape = tuple(int(n) for n in np.shape(term.control))
    k = len(np.atleast_2d(np.asarray(term.axes, dtype=np.float64)))
    if len(shape) != k or not 1 <= k <= 3:
        raise ValueError(f"polynomial term {term.name or '(unnamed)'}: control has {len(shape)} axes, "
                         f"axes has {k} (1 to 3 supported)")
    if term.tiling not in ("periodic", "none"):
        raise ValueError(f"polynomial term {term.name or '(unnamed)'}: unknown tiling {term.tiling!r}")
    return shape, term.tiling


def _grouped(design):
    """Enabled terms by family (design order within a family); polynomials stably sorted by signature."""
    groups = {family: [] for family in FAMILIES}
    polys = []
    constants = []
    for term in design.terms:
        if not term.enabled:
            continue
        family = _family(term)
        if family is None:
            constants.append(term)
        elif family == "polynomial":
            polys.append(term)
        else:
            groups[family].append(term)
    polys.sort(key=lambda term: _poly_signature(term))
    return constants, groups, polys


def structure_key(design, max_tile_steps: int = GPU_MAX_TILE_STEPS) -> tuple:
    """What the generated code depends on: hashable, free of every value.

    Equal for two designs whose enabled terms have the same families and counts, the same
    polynomial control shapes (axes count and degrees) and tilings, the same finite-or-infinite
    lines; the order of terms and the number of constant terms do not matter (constants are one
    summed uniform, families are summed in a fixed order).
    """
    _, groups, polys = _grouped(design)
    return ("fogcore.glsl", TEMPLATE_VERSION, int(max_tile_steps), GPU_MAX_MARCH_STEPS,
            tuple((family, len(groups[family])) for family in FAMILIES),
            tuple(_poly_signature(term) for term in polys))


@dataclass(frozen=True)
class _PolyLayout:
    """Where one polynomial's data lives in ``fog_poly`` (vec4 indices) and how its code looks."""

    id: int
    shape: tuple[int, ...]
    tiling: str
    base: int

    @property
    def axes(self) -> int:
        return len(self.shape)

    @property
    def mean_index(self) -> int:
        return self.base + self.axes

    @property
    def coeff_index(self) -> int:
        return self.base + self.axes + 1

    @property
    def n_floats(self) -> int:
        n = int(np.prod(self.shape))
        return n + (n if self.axes == 1 else 0)       # power coefficients (+ antiderivative's for 1 axis)

    @property
    def size(self) -> int:
        return self.axes + 1 + (self.n_floats + 3) // 4

    @property
    def nodes(self) -> int:
        return (sum(self.shape) - len(self.shape)) // 2 + 1   # as integrals.polynomial._integrate_pieces

    def ref(self, i: int) -> str:
        """GLSL reference to float ``i`` of the coefficient block."""
        return f"fog_poly[{self.coeff_index + i // 4}].{'xyzw'[i % 4]}"


def _horner(coeffs: np.ndarray, index, variables: list[str]) -> str:
    """Nested Horner expression of a tensor power-basis polynomial; ``index`` maps flat i -> GLSL ref."""
    shape = coeffs.shape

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


# --------------------------------------------------------------------------- the shader


class FogShader:
    """The generated GLSL of one design structure, and the per-frame uniforms of any design of it.

    Build with :meth:`from_design` (cached by :attr:`structure_key`). Attributes:

    * ``structure_key``: hashable; see :func:`structure_key`;
    * ``source``: the GLSL library (no ``#version``, no ``main``);
    * ``loop_bounds``: the GPU loop bounds (see the module docstring);
    * ``uniform_vec4_count`` / ``uniform_components``: the default-block uniform storage it needs.
    """

    def __init__(self, key: tuple):
        self.structure_key = key
        _, _, max_tile_steps, max_march_steps, counts, poly_signatures = key
        self.max_tile_steps = max_tile_steps
        self.counts = dict(counts)
        base = 0
        layouts = []
        for i, (shape, tiling) in enumerate(poly_signatures):
            layout = _PolyLayout(i, shape, tiling, base)
            layouts.append(layout)
            base += layout.size
        self._polys = tuple(layouts)
        self._poly_vec4 = base
        self.loop_bounds = {
            "polynomial_tile_crossings": max_tile_steps,
            "polynomial_tile_pieces": max_tile_steps + 1,
            "walking_polynomials": sum(1 for p in layouts if p.axes > 1 and p.tiling == "periodic"),
            "march_steps": max_march_steps,
        }
        self.uniform_vec4_count = (len(_GLOBAL_UNIFORMS) + self._poly_vec4
                                   + sum(n * _VEC4_PER_TERM[f] for f, n in self.counts.items()))
        self.uniform_components = 4 * self.uniform_vec4_count
        self.source = self._generate()

    # ----------------------------------------------------------------- construction

    @classmethod
    def from_design(cls, design, max_tile_steps: int = GPU_MAX_TILE_STEPS) -> "FogShader":
        """The shader for ``design``'s structure (one instance per structure key)."""
        return _shader_for_key(structure_key(design, max_tile_steps))

    def _generate(self) -> str:
        families, tau_sum, density_sum = [], [], []
        for family in FAMILIES:
            n = self.counts[family]
            if not n:
                continue
            families.append(_render_file(f"{family}.glsl", {"vec4_count": n * _VEC4_PER_TERM[family]}))
            for i in range(n):
                tau_sum.append(f"    tau += fog_tau_{family}({i}, o, p, u, L);")
                density_sum.append(f"    k += fog_rho_{family}({i}, x);")
        node_counts = set()
        if self._polys:
            families.append(f"// ---- polynomials: {len(self._polys)} terms, data in fog_poly ----\n"
                            f"uniform vec4 fog_poly[{self._poly_vec4}];\n")
        for poly in self._polys:
            families.append(self._poly_code(poly))
            if poly.axes > 1:
                node_counts.add(poly.nodes)
            tau_sum.append(f"    tau += fog_tau_poly{poly.id}(o, p, u, L);")
            density_sum.append(f"    k += fog_rho_poly{poly.id}(x);")
        structure = ", ".join(f"{n} {f}" for f, n in self.counts.items() if n) or "no families"
        if self._polys:
            structure += ", polynomials " + " ".join(
                f"{'x'.join(str(n - 1) for n in p.shape)}/{p.tiling}" for p in self._polys)
        return _render_file("library.glsl", {
            "structure": structure + " (+ constants)",
            "max_tile_steps": self.max_tile_steps,
            "max_march_steps": GPU_MAX_MARCH_STEPS,
            "forms": template("forms.glsl"),
            "gauss_legendre": _gauss_legendre_constants(sorted(node_counts)),
            "families": "\n".join(families),
            "tau_sum": "\n".join(tau_sum) or "    // (no terms besides constants)",
            "density_sum": "\n".join(density_sum) or "    // (no terms besides constants)",
        })

    def _poly_code(self, poly: _PolyLayout) -> str:
        n_coeff = int(np.prod(poly.shape))
        values = {"id": poly.id, "h": poly.base, "mean_index": poly.mean_index,
                  "degree": poly.shape[0] - 1, "tiling": poly.tiling}
        if poly.axes == 1:
            values["horner"] = _horner(np.zeros(poly.shape), poly.ref, ["r"])
            g = [poly.ref(n_coeff + j) for j in range(n_coeff)]
            lines = [f"    float T = {g[-1]};", "    float R = T;"]
            for gj in reversed(g[:-1]):
                lines.append(f"    T = {gj} + rb * T;")
                lines.append("    R = T + ra * R;")
            lines.append("    return R;")
            values["mean_body"] = "\n".join(lines)
            return _render_file("poly1_common.glsl", values) + "\n" + _render_file(f"poly1_{poly.tiling}.glsl", values)
        k = poly.axes
        vec, bvec = f"vec{k}", f"bvec{k}"
        comps = "xyz"[:k]
        rows = [f"fog_poly[{poly.base + j}]" for j in range(k)]
        values.update({
            "axes": k, "vec": vec, "bvec": bvec, "nodes": poly.nodes,
            "degrees": "x".join(str(n - 1) for n in poly.shape),
            "line_degree": sum(poly.shape) - k,
            "q_expr": f"{vec}(" + ", ".join(f"dot({r}.xyz, x) - {r}.w" for r in rows) + ")",
            "slope_expr": f"{vec}(" + ", ".join(f"dot({r}.xyz, u)" for r in rows) + ")",
            "horner": _horner(np.zeros(poly.shape), poly.ref, [f"r.{c}" for c in comps]),
        })
        code = _render_file("polyn_common.glsl", values)
        if poly.tiling == "periodic":
            values["advance"] = _advance_code(comps)
            return code + "\n" + _render_file("polyn_periodic.glsl", values)
        return code + "\n" + _render_file("polyn_none.glsl", values)

    # ----------------------------------------------------------------- per-frame values

    def uniforms(self, design, t: float = 0.0, sun_direction=None, origin=None) -> dict:
        """Uniform name -> value for ``design`` at time ``t`` (seconds).

        ``design`` must have this shader's structure (at time ``t``, after its animation tracks;
        otherwise ValueError: build another shader). ``sun_direction`` points towards the sun
        (normalised here; None: no in-scattering glow). ``origin`` (3,) is the frame origin
        the GLSL positions are relative to (default (0, 0, 0)). Values are Python floats, tuples,
        or float32 arrays of shape (n, 4) for the ``vec4`` arrays.
        """
        frame = design.at(t)
        key = structure_key(frame, self.max_tile_steps)
        if key != self.structure_key:
            raise ValueError("the design's structure differs from this shader's (a term added, removed, "
                             "disabled, or a degree / tiling / line length changed): build "
                             "FogShader.from_design(design) again")
        origin = np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64).reshape(3)
        displacement = frame.wind.displacement(t)
        constants, groups, polys = _grouped(frame)
        out = {"fog_constant": float(sum(float(term.weight) for term in constants))}
        for family in FAMILIES:
            if not groups[family]:
                continue
            rows = [_pack(family, term, term.wind * displacement, origin) for term in groups[family]]
            out[f"fog_{family}"] = np.concatenate(rows).astype(np.float32)
        if polys:
            data = np.zeros((self._poly_vec4, 4))
            for layout, term in zip(self._polys, polys):
                data[layout.base:layout.base + layout.size] = _poly_data(layout, term, term.wind * displacement,
                                                                         origin)
            out["fog_poly"] = data.astype(np.float32)
        sky = frame.sky_distance
        out["fog_view"] = (float(frame.start_distance), float(frame.max_distance),
                           float(1.0 - frame.max_opacity), float(sky) if sky is not None else -1.0)
        out["fog_color_rgb"] = tuple(float(c) for c in frame.fog_color)
        sun = None if sun_direction is None else np.asarray(sun_direction, dtype=np.float64).reshape(3)
        if sun is not None and np.linalg.norm(sun) > 0:
            sun = sun / np.linalg.norm(sun)
            out["fog_sun"] = tuple(float(c) for c in sun)
        else:
            sun = None
            out["fog_sun"] = (0.0, 1.0, 0.0)
        glow = frame.inscattering
        if glow is not None and sun is not None:
            out["fog_inscatter"] = tuple(float(glow.strength * c) for c in glow.color) + (float(glow.exponent),)
        else:
            out["fog_inscatter"] = (0.0, 0.0, 0.0, 1.0)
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
        return f"FogShader({self.counts}, polynomials={[(p.shape, p.tiling) for p in self._polys]})"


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
    return FogShader(key)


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


# --------------------------------------------------------------------------- packing (float64 -> f4)


def _v(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64).reshape(3)


def _pack(family: str, term, shift: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """The vec4 rows of one term (see each family's template for the layout)."""
    w = float(term.weight)
    if family == "cosine":
        lam = float(term.wavelength)
        a = _v(term.direction)
        k = 2.0 * math.pi / lam
        # k a . (origin - shift), a . x reduced modulo the wavelength first (exact fmod), then mod 2 pi
        phase = math.remainder(float(term.phase) + k * math.fmod(float(a @ (origin - shift)), lam), 2.0 * math.pi)
        return np.array([[*(k * a), phase], [w, 0.0, 0.0, 0.0]])
    if family == "height":
        return np.array([[float(term.falloff), float(term.base) + shift[1] - origin[1], w, 0.0]])
    if family == "gaussian":
        sigma = float(term.sigma)
        return np.array([[*(_v(term.center) + shift - origin), w],
                         [1.0 / (sigma * math.sqrt(2.0)), sigma * math.sqrt(2.0), 0.0, 0.0]])
    if family == "point":
        return np.array([[*(_v(term.center) + shift - origin), w], [float(term.c), float(term.d), 0.0, 0.0]])
    if family == "sphere":
        return np.array([[*(_v(term.center) + shift - origin), w],
                         [float(term.c), float(term.d), float(term.radius) ** 2, 1.0 / float(term.c)]])
    if family in ("line", "segment"):
        length = float(term.length) if term.length is not None else 0.0
        return np.array([[*(_v(term.point) + shift - origin), w], [*_v(term.direction), float(term.c)],
                         [float(term.d), length, 0.0, 0.0]])
    raise AssertionError(family)


@lru_cache(maxsize=256)
def _power_coefficients(shape: tuple, control: bytes) -> np.ndarray:
    """bernstein.to_power of a control array (given as shape + float64 bytes), cached: the uniforms
    are rebuilt every frame and the control values rarely change between frames."""
    power = bernstein.to_power(np.frombuffer(control, dtype=np.float64).reshape(shape))
    power.setflags(write=False)
    return power


def _poly_data(layout: _PolyLayout, term, shift: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Rows of one polynomial: axes (a/C, offset'/C), (w mean, 0, 0, 0), packed w * coefficients."""
    axes = np.atleast_2d(np.asarray(term.axes, dtype=np.float64))
    k = axes.shape[0]
    half = np.broadcast_to(np.asarray(term.half_width, dtype=np.float64), (k,))
    offset = np.asarray(term.offset, dtype=np.float64)
    offset = np.broadcast_to(offset if offset.size else 0.0, (k,))
    w = float(term.weight)
    rows = np.zeros((layout.size, 4))
    for j in range(k):
        # q = (a . (x_local + origin - shift) - offset) / C = (a / C) . x_local - offset' / C
        off = float(offset[j]) + float(axes[j] @ (shift - origin))
        if layout.tiling == "periodic":                   # the field has period 2 C: keep q small
            period = 2.0 * float(half[j])
            off -= period * round(off / period)
        rows[j] = [*(axes[j] / half[j]), off / half[j]]
    control = term.control_array
    rows[k, 0] = w * float(control.mean())
    power = w * _power_coefficients(control.shape, np.ascontiguousarray(control, dtype=np.float64).tobytes())
    floats = power.ravel()
    if k == 1:
        floats = np.concatenate([floats, floats / np.arange(1, floats.size + 1)])   # antiderivative coefficients a_j / (j + 1)
    block = np.zeros(4 * (layout.size - k - 1))
    block[:floats.size] = floats
    rows[k + 1:] = block.reshape(-1, 4)
    return rows
