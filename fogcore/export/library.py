"""The exported fog functions of a design, as one language-neutral tree (:mod:`.dialect`).

Built from the renderer's own GLSL library (``fogcore.shader.glsl.FogShader``, read through the description of
:mod:`fogcore.shader.description`: the closed forms of
every term family, the design's structure) by turning its uniforms into the members of one
``FogFrame`` struct that ``fog_frame(t, eye)`` fills with the design's values at time t
(:mod:`.timeline`), and adding the public functions, the same in every language::

    float fog_density(vec3 p, float t)                 // K at world point p, 1/scene unit
    float fog_optical_depth(vec3 eye, vec3 p, float t) // tau along eye -> p, closed form
    float fog_transmittance(vec3 eye, vec3 p, float t) // f: start / max distance, max opacity
    vec3  fog_color(vec3 view_dir, vec3 sun_dir)       // C_fog(u), in-scattering included (t = 0)
    vec3  fog_apply(vec3 color, vec3 eye, vec3 p, float t, vec3 sun_dir)   // f C + (1 - f) C_fog

Inside, every position is taken relative to the eye (or to p for the density) before the closed
forms run, so world coordinates of 1e5 keep float32 accuracy (see :mod:`.timeline`).
"""
from __future__ import annotations

import copy
import re

from .. import io
from ..shader.description import ShaderDescription, _grouped, structure_key
from ..shader.glsl import FogShader
from . import dialect as d
from . import timeline as tl

#: Top-level design fields (and term lists) whose tracks an export carries.
CARRIED_TRACKS = ("terms", "fog_color", "inscattering", "start_distance", "max_distance", "max_opacity")
_COLOR_TRACKS = ("fog_color", "inscattering")
_ENTRY = ("fog_tau", "fog_density")          # the renderer library's functions the export builds on
_DROPPED_GLOBALS = ("fog_tile_walk_truncated",)


def build(design) -> d.Program:
    """The whole exported program of ``design`` with the ``fog_`` prefix (:class:`~.timeline.ExportError`
    for what it cannot carry)."""
    still = design.at(0.0)
    _check_fixed_structure(design, still)
    library = _library_tree(FogShader.from_design(still).source)
    document = value_document(design)
    uniforms = [m for m in library.items if isinstance(m, d.Struct)][0].members
    frame_code = _frame_code(design, still, document)
    extra = d.parse(_struct_code(uniforms) + "\n" + frame_code + "\n" + _api_code(design, document))
    struct = extra.items[0]
    library.items = [struct] + [item for item in library.items if not isinstance(item, d.Struct)] + extra.items[1:]
    return library


def with_prefix(source: str, prefix: str) -> str:
    """``source`` (GLSL subset text) with the ``fog_`` / ``FOG_`` / ``FogFrame`` names renamed for ``prefix``."""
    stem = prefix.rstrip("_")
    if stem == "fog":
        return source
    source = re.sub(r"\bfog_", stem + "_", source)
    source = re.sub(r"\bFOG_", stem.upper() + "_", source)
    return re.sub(r"\bFogFrame\b", stem[:1].upper() + stem[1:] + "Frame", source)


# --------------------------------------------------------------------------- structure


def _check_fixed_structure(design, still) -> None:
    if design.animation is None:
        return
    key = structure_key(still)
    for track in design.animation.tracks:
        for k in track.keys:
            if structure_key(design.at(k.t)) != key:
                raise tl.ExportError(f"track {track.target}: it changes the design's structure at t = {k.t:g} s "
                                     "(a term appears, vanishes or changes its degree): the export needs one "
                                     "structure for all times")


def value_document(design) -> dict:
    """The design's complete JSON document as :class:`~.timeline.Val` (tracks not yet applied)."""
    document = io.to_dict(design, complete=True)
    document.pop("animation", None)
    return tl.as_vals(document)


# --------------------------------------------------------------------------- the renderer's library


def _library_tree(source: str) -> d.Program:
    """The renderer's GLSL library reduced to what the export calls, uniforms moved into ``FogFrame F``."""
    program = d.parse(source)
    uniforms = {item.decl.name: item.decl for item in program.items
                if isinstance(item, d.Global) and item.qualifier == "uniform"}
    functions = {}
    for fn in program.functions():
        functions.setdefault(fn.name, []).append(fn)
    keep = _reachable(functions, _ENTRY)
    users = _frame_users([fn for fn in program.functions() if fn.name in keep], set(uniforms))
    items, pending = [], []
    for item in program.items:
        if isinstance(item, d.Comment):
            pending.append(item)           # kept with the function or constant it introduces
            continue
        if isinstance(item, d.Function) and item.name in keep:
            item.body = _rewrite_body(item.body, set(uniforms), users)
            if item.name in users:
                item.params.insert(0, ("FogFrame", "F"))
            if item.name == "fog_density":
                item.name = "fog_density_local"
            items += pending + [item]
        elif isinstance(item, d.Global) and item.qualifier == "const":
            items.append(item)              # (the library's comments before them speak of uniforms)
        pending = []
    named = {n.id for n in d.walk([i for i in items if isinstance(i, d.Function)]) if isinstance(n, d.Name)}
    items = [i for i in items if not isinstance(i, d.Global) or i.decl.name in named]   # constants in use
    used = _referenced_uniforms(items, set(uniforms)) | {"fog_constant", "fog_view"}
    items.insert(0, d.Struct("FogFrame", [uniforms[name] for name in uniforms if name in used]))
    program.items = items
    return program


def _calls(fn: d.Function) -> set[str]:
    return {node.fn for node in d.walk(fn.body) if isinstance(node, d.Call)}


def _reachable(functions: dict, roots) -> set[str]:
    seen, todo = set(), list(roots)
    while todo:
        name = todo.pop()
        if name in seen or name not in functions:
            continue
        seen.add(name)
        for fn in functions[name]:
            todo.extend(_calls(fn))
    return seen


def _frame_users(fns: list, uniforms: set) -> set[str]:
    """Names of the functions that read a uniform, directly or through a call."""
    users = {fn.name for fn in fns if any(isinstance(n, d.Name) and n.id in uniforms for n in d.walk(fn.body))}
    changed = True
    while changed:
        changed = False
        for fn in fns:
            if fn.name not in users and _calls(fn) & users:
                users.add(fn.name)
                changed = True
    return users


def _referenced_uniforms(items, uniforms: set) -> set[str]:
    return {n.name for n in d.walk(items) if isinstance(n, d.Member) and isinstance(n.base, d.Name)
            and n.base.id == "F" and n.name in uniforms}


def _rewrite_body(body: list, uniforms: set, users: set) -> list:
    out = []
    for stmt in body:
        if isinstance(stmt, d.Assign) and isinstance(stmt.target, d.Name) and stmt.target.id in _DROPPED_GLOBALS:
            continue
        out.append(_rewrite(stmt, uniforms, users))
    return out


def _rewrite(node, uniforms: set, users: set):
    """``node`` with uniform ``u`` read as ``F.u`` and ``F`` passed to every frame user."""
    if isinstance(node, list):
        return _rewrite_body(node, uniforms, users)
    if isinstance(node, d.Name) and node.id in uniforms:
        return d.Member(d.Name("F"), node.id)
    if not hasattr(node, "__dataclass_fields__"):
        return node
    new = copy.copy(node)
    for name in node.__dataclass_fields__:
        value = getattr(node, name)
        if isinstance(value, list) and name != "params":
            setattr(new, name, _rewrite_body(value, uniforms, users))
        elif hasattr(value, "__dataclass_fields__"):
            setattr(new, name, _rewrite(value, uniforms, users))
    if isinstance(new, d.Call) and new.fn in users:
        new.args = [d.Name("F")] + new.args
    return new


# --------------------------------------------------------------------------- generated code


def _struct_code(uniforms) -> str:
    members = "".join(f"    {m.type} {m.name}{f'[{m.size}]' if m.size is not None else ''};\n" for m in uniforms)
    return f"struct FogFrame {{\n{members}}};\n"


def _track_code(design, document: dict, wanted) -> list[str]:
    """Statements computing the tracks whose target starts with one of ``wanted`` (their values
    written into ``document``); ``tt`` is the tracks' time."""
    if design.animation is None or not design.animation.tracks:
        return []
    anim = design.animation
    lines = [f"    float tt = t - {tl.literal(anim.duration)} * floor(t / {tl.literal(anim.duration)});"
             if anim.loop else "    float tt = t;"]
    for index, track in enumerate(anim.tracks):
        if track.target.split("/")[1] not in wanted:
            continue
        lines += tl.track_position(index, track)
        statements, value = tl.track_values(index, track)
        lines += statements
        tl.assign(document, track.target, value, CARRIED_TRACKS)
    return lines if len(lines) > 1 else []


def _frame_code(design, still, document: dict) -> str:
    """``FogFrame fog_frame(float t, vec3 eye)``: every packed value at time t, relative to ``eye``."""
    for track in (design.animation.tracks if design.animation else ()):
        if track.target.split("/")[1] not in CARRIED_TRACKS:
            tl.assign(document, track.target, None, CARRIED_TRACKS)       # raises the one-line refusal
    lines = ["// The design at time t (seconds) with every position relative to eye (scene units).",
             "FogFrame fog_frame(float t, vec3 eye) {", "    FogFrame F;", "    vec3 D = fog_wind(t);"]
    lines += _track_code(design, document, [c for c in CARRIED_TRACKS if c not in _COLOR_TRACKS])
    eye = [tl.Val(code=f"eye.{c}") for c in "xyz"]
    wind = [tl.Val(code=f"D.{c}") for c in "xyz"]
    for array, row, packed in packed_rows(still, document, wind, eye):
        lines.append(f"    F.fog_{array}{'' if row is None else f'[{row}]'} = "
                     f"{packed if row is None else tl.vec4(packed)};")
    lines += ["    return F;", "}"]
    return tl.wind_function(design.wind) + "\n\n" + "\n".join(lines) + "\n"


def packed_rows(still, document: dict, wind, eye):
    """(array, row, values) of every packed value of ``still`` (the design at t = 0 for the structure)
    read from ``document`` (:class:`~.timeline.Val` values, tracks applied), wind displacement ``wind``
    and eye ``eye`` (three :class:`~.timeline.Val` each): ("constant", None, Val), ("view", None, vec4
    text) and every family row, in the renderer's layout (``ShaderDescription.frame``)."""
    terms = document["terms"]
    index_of = {id(term): i for i, term in enumerate(still.terms)}
    summed, groups = _grouped(still)
    constant = tl.Val(0.0)
    for term in summed:
        constant = constant + terms[index_of[id(term)]]["weight"]
    yield "constant", None, constant
    view = [document["start_distance"], document["max_distance"], 1.0 - document["max_opacity"], -1.0]
    yield "view", None, tl.vec4(view)
    for use in ShaderDescription.from_design(still).codes:
        for slot, (term, _) in zip(use.slots, groups[use.code.name]):
            values = terms[index_of[id(term)]]
            shift = [values["wind"] * c for c in wind]
            if use.code.per_term:
                rows = tl.pack_polynomial(slot.signature[1], slot.rows, values, shift, eye)
            else:
                rows = tl.pack_term(use.code.name, values, shift, eye)
            for j, packed in enumerate(rows):
                yield use.code.array_name, slot.base + j, packed


def _api_code(design, document: dict) -> str:
    """The public functions (see the module docstring), GLSL subset."""
    color_lines = _track_code(design, document, _COLOR_TRACKS)
    base = document["fog_color"]
    glow = document.get("inscattering")
    if glow is not None:
        strength = glow["strength"]
        tint = tl.vec4([strength * c for c in glow["color"]] + [glow["exponent"]])
    else:
        tint = "vec4(0.0, 0.0, 0.0, 1.0)"
    return f"""
// K at world point p, time t: extinction in 1 / scene unit.
float fog_density(vec3 p, float t) {{
    FogFrame F = fog_frame(t, p);
    return fog_density_local(F, vec3(0.0, 0.0, 0.0));
}}

// tau along the segment eye -> p at time t (closed form, dimensionless).
float fog_optical_depth(vec3 eye, vec3 p, float t) {{
    FogFrame F = fog_frame(t, eye);
    vec3 dv = p - eye;
    float L = length(dv);
    vec3 u = L > 0.0 ? dv / L : vec3(1.0, 0.0, 0.0);
    return fog_tau(F, vec3(0.0, 0.0, 0.0), dv, u, L);
}}

// f from eye to the seen point p: exp(-tau) from start_distance along the ray, 0 beyond max_distance,
// never below 1 - max_opacity (all as animated at t).
float fog_transmittance(vec3 eye, vec3 p, float t) {{
    FogFrame F = fog_frame(t, eye);
    vec3 dv = p - eye;
    float L = length(dv);
    vec3 u = L > 0.0 ? dv / L : vec3(1.0, 0.0, 0.0);
    float start = min(F.fog_view.x, L);
    float tau = fog_tau(F, start * u, dv, u, L - start);
    float f = L > 0.0 ? exp(-max(tau, 0.0)) : 1.0;
    f = L > F.fog_view.y ? 0.0 : f;
    return max(f, F.fog_view.z);
}}

// C_fog seen along view_dir at time t: the fog colour plus the in-scattering glow towards sun_dir
// (a zero sun_dir: no glow); linear RGB.
vec3 fog_color_at(vec3 view_dir, vec3 sun_dir, float t) {{
{chr(10).join(color_lines)}
    vec3 base = vec3({base[0]}, {base[1]}, {base[2]});
    vec4 glow = {tint};
    float view_len = length(view_dir);
    float sun_len = length(sun_dir);
    float c = dot(view_dir, sun_dir) / max(view_len * sun_len, 1.0e-30);
    c = view_len * sun_len > 0.0 ? max(c, 0.0) : 0.0;
    return base + glow.xyz * pow(c, glow.w);
}}

// C_fog(u) at t = 0 (tracks on the fog colour: use fog_apply, which reads them at its t).
vec3 fog_color(vec3 view_dir, vec3 sun_dir) {{
    return fog_color_at(view_dir, sun_dir, 0.0);
}}

// C = f C + (1 - f) C_fog: the scene colour `color` (linear RGB) seen from eye at world point p.
vec3 fog_apply(vec3 color, vec3 eye, vec3 p, float t, vec3 sun_dir) {{
    float f = fog_transmittance(eye, p, t);
    return f * color + (1.0 - f) * fog_color_at(p - eye, sun_dir, t);
}}
"""
