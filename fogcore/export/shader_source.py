"""The exported source text of a design in one shader language: header comment + emitted functions."""
from __future__ import annotations

import textwrap

from . import dialect, library
from .emit_glsl import GlslEmitter
from .emit_godot import GodotEmitter
from .emit_hlsl import HlslEmitter
from .emit_wgsl import WgslEmitter

#: language -> (emitter, words for the header)
LANGUAGES = {
    "glsl": (GlslEmitter, "GLSL 3.30 core and GLSL ES 3.00 (WebGL 2); no #version line, no main"),
    "hlsl": (HlslEmitter, "HLSL, shader model 5 or later (Unity, Unreal, DXC, FXC, glslang)"),
    "wgsl": (WgslEmitter, "WGSL (WebGPU, wgpu, Bevy)"),
    "godot": (GodotEmitter, "Godot 4 shading language"),
}

#: How to call the functions from each language's engines (header lines; ``{p}`` is the prefix).
_USAGE = {
    "glsl": ["Paste or #include this text before your fragment shader's main (WebGL 2: after its",
             "`precision highp float;`), then e.g. color.rgb = {p}apply(color.rgb, cameraPos, worldPos, time, sunDir);"],
    "hlsl": ["Unity (Shader Graph): a Custom Function node, Type File, Source this file, Name {p}apply",
             "(it calls {p}apply_float at the end of this file: inputs Color, Eye, WorldPos, Time, SunDir,",
             "output Out; feed it the Camera node's position, the Position node (World), the Time node).",
             "Unreal: a Custom expression node whose Include File Paths lists this file (under a shader",
             "directory mapping), Output Type CMOT Float 3, Code `return {p}apply(Color, Eye, WorldPos, Time, SunDir);`",
             "with inputs from CameraPositionWS, AbsoluteWorldPosition (Unreal: z up, cm: convert)."],
    "wgsl": ["Concatenate this text with your shader module (Bevy: a #import-free helper file added to your",
             "material's shader), then e.g. let c = {p}apply(color, eye, world_pos, time, sun_dir);"],
    "godot": ["In a spatial shader: #include \"res://path/to/this.gdshaderinc\" and call e.g.",
              "ALBEDO = {p}apply(ALBEDO, CAMERA_POSITION_WORLD, world_pos, TIME, sun_dir);"],
}

#: What the export does not carry (header lines; ``{p}`` is the prefix).
_CANNOT = [
    "sky_distance (rays that hit nothing: the caller picks p) and tracks on it; tracks that change the structure.",
    "{p}color(view_dir, sun_dir) has no time argument: it reads tracks on the colour at t = 0",
    "({p}apply reads them at its t).",
    "The renderer's truncated-tile-walk flag is not exported: a 2-3 axis periodic polynomial integrates",
    "the first 65 tiles a segment crosses exactly and the rest as length x tile mean.",
]


HEADER_MARK = "exported by fogdesign from"
"""Words of every export's first comment line (how a re-export knows a file beside it as its own)."""


def frame_lines(origin, up: str = "y") -> list[str]:
    """The header lines of an export in a local frame (``origin``, (3,) scene units, not the world origin): the
    point (for a scene whose mesh file is z up, ``up``, in that file's axes too:
    :func:`~fogcore.export.local_frame.units_words`), what to subtract, and why (a far design's world coordinates
    are coarse in float32)."""
    from .local_frame import input_words, origin_text

    text = (f"Local frame: {input_words(origin, up)}. The design is moved by -{origin_text(origin)}: an engine that "
            "places its world relative to that point (a large-world or floating origin, origin shifting, Cesium's "
            "relative-to-centre) passes its own positions; world coordinates are too coarse in float32 out there "
            "(steps of 0.5 at 5e6).")
    return textwrap.wrap(text, 96, subsequent_indent="  ")


def header(design, language: str, source: str, prefix: str, origin=None, up: str = "y") -> str:
    """The header comment: name, file, the local frame (``origin`` given: :func:`frame_lines`, ``up`` as it takes
    it), conventions, how to call, what is not carried, float32 error."""
    from .accuracy import ERROR_NOTE

    p = prefix.rstrip("_") + "_"
    points, far_from = ("world points", "the origin") if origin is None else ("local", "its point")
    lines = [
        f"fog design {design.name or '(unnamed)'!r}, {HEADER_MARK} {source}",
        *(frame_lines(origin, up) if origin is not None else []),
        f"Language: {LANGUAGES[language][1]}.",
        "Conventions: y up, lengths in scene units, time t in seconds, colours linear RGB, directions",
        "need not be unit. Every value of the design is a constant below; time (wind and tracks) is inside.",
        "Functions:",
        f"  float {p}density(vec3 p, float t)                 extinction K at world point p (1 / scene unit)",
        f"  float {p}optical_depth(vec3 eye, vec3 p, float t) tau along eye -> p, closed form",
        f"  float {p}transmittance(vec3 eye, vec3 p, float t) f: start/max distance, max opacity",
        f"  vec3  {p}color(vec3 view_dir, vec3 sun_dir)       C_fog, in-scattering towards sun_dir (0: none)",
        f"  vec3  {p}apply(vec3 color, vec3 eye, vec3 p, float t, vec3 sun_dir)   f C + (1 - f) C_fog",
        f"Positions are {points}; the functions subtract the eye (the density: p) before anything",
        f"else, so they stay accurate far from {far_from}:",
        *textwrap.wrap(ERROR_NOTE, 96, initial_indent="  ", subsequent_indent="  "),
        "How to call:", *("  " + u.format(p=p) for u in _USAGE[language]),
        "Not carried:", *("  " + c.format(p=p) for c in _CANNOT),
    ]
    return "\n".join("// " + line for line in lines) + "\n\n"


def program(design, prefix: str = "fog_") -> dialect.Program:
    """The design's exported tree with ``prefix`` applied (GLSL text round trip)."""
    tree = library.build(design)
    text = GlslEmitter(tree).emit()
    return dialect.parse(library.with_prefix(text, prefix))


def emit(design, language: str, source: str = "<design>", prefix: str = "fog_", tree=None, origin=None,
         up: str = "y") -> str:
    """The full text of ``design`` in ``language`` (``glsl``, ``hlsl``, ``wgsl`` or ``godot``). ``origin``, a world
    point ((3,) scene units) other than the world origin: the functions take positions relative to it, ``design``
    moved by :func:`~fogcore.export.local_frame.local_design` and the header saying so (``tree``, if given, is then
    the moved design's); :class:`~fogcore.export.timeline.ExportError` for a design with
    :func:`~fogcore.export.local_frame.unmovable_tracks`. The world origin or None: the text as without. ``up``: the
    up axis of the mesh file of the scene ``origin`` was taken from, whose axes the header names the point in too."""
    from ..errors import DesignError
    from .local_frame import is_world, local_design, unmovable_tracks
    from .timeline import ExportError

    if origin is not None and is_world(origin):
        origin = None
    if origin is not None:
        blockers = unmovable_tracks(design)
        if blockers:
            raise ExportError(f"its track {blockers[0]} turns layers anchored at the world origin, which a local "
                              "frame cannot carry; export it without --origin (in world coordinates, as coarse as "
                              "float32 is far out)")
        try:
            design = local_design(design, origin)
        except DesignError as error:       # the point is so far from the fog that its positions leave the bounds
            fix = "take a world point nearer the fog as the origin (--origin), or export in world coordinates"
            raise ExportError(str(DesignError([f"{problem}; {fix}" for problem in error.problems]))) from None
    emitter_class = LANGUAGES[language][0]
    tree = program(design, prefix) if tree is None else tree
    text = header(design, language, source, prefix, origin, up) + emitter_class(tree).emit()
    if language == "hlsl":
        p = prefix.rstrip("_") + "_"
        text += (f"\n// Unity Shader Graph's Custom Function node (Type File, Name {p}apply) calls this one.\n"
                 f"void {p}apply_float(float3 Color, float3 Eye, float3 WorldPos, float Time, float3 SunDir, "
                 f"out float3 Out) {{\n    Out = {p}apply(Color, Eye, WorldPos, Time, SunDir);\n}}\n")
    return text
