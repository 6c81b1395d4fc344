"""``fogdesign export glsl|hlsl|wgsl|godot DESIGN --out PATH [--prefix NAME] [--origin X,Y,Z | --origin auto
--scene SCENE]``: shader code files.

``--origin`` writes a design far from the origin (georeferenced, 5e6 units out) in a local frame, as game engines
place such worlds (a large-world or floating origin): the functions take positions relative to that world point
(the design moved by :func:`~fogcore.export.local_frame.local_design`), which the header and the printed line name.
``auto`` takes the point the scene exports (mitsuba, blender, threejs) write ``--scene`` relative to
(:func:`~fogcore.export.local_frame.local_origin`), so the fog lines up with a scene exported in that frame.

Each writes its files atomically (a temporary file beside each, then renames): a failed export
leaves nothing behind. ``godot`` writes PATH (a ``shader_type fog;`` shader for a FogVolume,
self-contained) and PATH with the suffix ``.gdshaderinc`` (the functions alone, for spatial
shaders).
"""
from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from ..atomic import temporary_beside
from ..errors import UsageError
from ..overwrite import check_replaceable, has_header
from ..scene_flags import add_scene_flags, check_up, scene_of
from .cli_common import fail, load_design
from .local_frame import input_words, is_world, local_origin

_PREFIX = re.compile(r"^[A-Za-z][A-Za-z0-9]*_?$")

#: format -> default file suffix
SUFFIXES = {"glsl": ".glsl", "hlsl": ".hlsl", "wgsl": ".wgsl", "godot": ".gdshader"}


def add_arguments(p) -> None:
    p.add_argument("design", metavar="DESIGN", help="fog design file (.json)")
    p.add_argument("--out", required=True, metavar="PATH", help="the file to write (godot: NAME.gdshader, and NAME.gdshaderinc "
                                                             "beside it)")
    p.add_argument("--prefix", default="fog_", metavar="NAME",
                   help="the functions' name prefix instead of fog_ (letters and digits), so that two "
                        "designs can live in one program")
    p.add_argument("--origin", metavar="X,Y,Z|auto",
                   help="a world point (scene units): the functions take the eye and p minus it, for a design far "
                        "from the origin; auto: the point the scene exports write --scene relative to (give a "
                        "negative first number as --origin=-5e6,0,0)")
    add_scene_flags(p, required=False, help="with --origin auto: the scene (JSON or mesh file) whose point it takes")


def parse_origin(args):
    """(the world point (3,) float64, scene units, that ``--origin`` names (``auto``: the local origin of
    ``--scene``'s bounds, loading it), or None without ``--origin``; the up axis of the mesh file it was taken from,
    "y" for a point given as numbers, which are fogdesign's axes); :class:`UsageError` for malformed text, for
    ``auto`` without ``--scene`` and for ``--scene`` (or ``--up``) without ``auto``, which would read it for
    nothing."""
    check_up(args)
    auto = args.origin is not None and args.origin.strip().lower() == "auto"
    if args.scene is not None and not auto:
        raise UsageError(f"--scene {args.scene!r}: only --origin auto reads a scene; give --origin auto with it, "
                         "or leave --scene out")
    if auto and args.scene is None:
        raise UsageError("--origin auto: takes the point of a scene's local frame; give --scene SCENE with it, "
                         "or --origin X,Y,Z")
    if args.origin is None:
        return None, "y"
    if auto:
        scene = scene_of(args)
        return local_origin(scene.bounds), scene.up
    try:
        point = np.array([float(v) for v in args.origin.split(",")], np.float64)
    except ValueError:
        point = np.zeros(0)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise UsageError(f"--origin {args.origin!r}: give three numbers X,Y,Z in scene units, e.g. "
                         "--origin=5000000,301,-4000000, or auto with --scene SCENE")
    return point, "y"


def check_prefix(text: str) -> str:
    if not _PREFIX.match(text):
        raise UsageError(f"--prefix {text!r}: give letters and digits starting with a letter, e.g. mist_")
    prefix = text.rstrip("_") + "_"
    if prefix == "gl_":
        raise UsageError(f"--prefix {text!r}: GLSL reserves every name that starts with gl_, so the functions "
                         "would not compile; give another, e.g. mist_")
    return prefix


def check_suffix(fmt: str, out: Path, what: str | None = None) -> None:
    """:class:`UsageError` for a file name that says another language than ``fmt`` writes (``export glsl --out
    fog.wgsl``), and for a godot shader named ``.gdshaderinc``, the name of the include written beside it
    (``--out fog.gdshaderinc`` wrote the functions alone over the fog shader of the same name). Any other name
    (``fog.frag``, ``fog.inc``) is the user's choice. ``what`` names the file in the message (default: its
    path; the command line says ``--out 'PATH'``)."""
    what = what or repr(str(out))
    suffix = out.suffix.lower()
    if fmt == "godot" and suffix == ".gdshaderinc":
        raise UsageError(f"{what}: that is the name of the include written beside the shader; give the shader's "
                         f"name, ending in .gdshader, e.g. {out.stem}.gdshader")
    other = {**{s: f for f, s in SUFFIXES.items()}, ".gdshaderinc": "godot"}.get(suffix, fmt)
    if other != fmt:
        raise UsageError(f"{what}: {suffix} is the {other} export's suffix, this writes {fmt}; give a name "
                         f"ending in {SUFFIXES[fmt]}, or run fogdesign export {other}")


def godot_fog_shader(functions: str, prefix: str) -> str:
    """The FogVolume shader around the Godot functions (``functions`` starts with its header)."""
    return ("shader_type fog;\n\n" + functions +
            "\n// Godot integrates DENSITY on its own froxel grid (Environment > Volumetric Fog), scaled by\n"
            "// the FogVolume's material density; TIME wraps after 3600 s (Project Settings > rendering).\n"
            "void fog() {\n"
            f"    DENSITY = max({prefix}density(WORLD_POSITION, TIME), 0.0);\n"
            f"    ALBEDO = {prefix}color_at(vec3(0.0), vec3(0.0), TIME);\n"
            "}\n")


def shader_files(fmt: str, design, out: Path, source: str, prefix: str = "fog_", origin=None,
                 up: str = "y") -> dict[Path, str]:
    """Path -> text of the files ``fmt`` writes for ``design`` at ``out``: ``out`` itself (the user named it,
    so it is replaced) and, for godot, the ``.gdshaderinc`` beside it, which replaces only an earlier export's
    (:class:`UsageError` for one of the user's, see :mod:`fogcore.overwrite`). ``origin``: the world point ((3,) scene
    units) the functions take positions relative to (:func:`~fogcore.export.shader_source.emit`), None for world ones;
    ``up``: the up axis of the mesh file of the scene it was taken from, the header naming the point in its axes too."""
    from .shader_source import HEADER_MARK, emit

    check_suffix(fmt, out)
    text = emit(design, fmt, source, prefix, origin=origin, up=up)
    if fmt != "godot":
        return {out: text}
    include = out.with_suffix(".gdshaderinc")
    earlier = [include.name] if has_header(include, HEADER_MARK) else []
    check_replaceable(include.parent, [include.name], earlier)
    return {out: godot_fog_shader(text, prefix), include: text}


def write_atomically(files: dict[Path, str]) -> None:
    """Write every file through a temporary beside it (with the mode a new file gets under the umask),
    then rename them all; on failure remove the temporaries (the targets are untouched)."""
    temps = []
    try:
        for path, text in files.items():
            temp = temporary_beside(path.parent, f".{path.name}.", ".part")
            temps.append((temp, path))
            temp.write_text(text, encoding="utf-8")
        for temp, path in temps:
            os.replace(temp, path)
    finally:
        for temp, _ in temps:
            temp.unlink(missing_ok=True)


def check_out(text: str, fmt: str) -> Path:
    """The file ``--out`` names for ``fmt``; :class:`UsageError` (exit 2) if it cannot be one."""
    out = Path(text)
    check_suffix(fmt, out, f"--out {text!r}")
    if out.is_dir():
        raise UsageError(f"--out {text!r}: is a folder; give a file path")
    if not out.parent.is_dir():
        raise UsageError(f"--out {text!r}: the folder {str(out.parent)!r} does not exist; create it or give another "
                         "path")
    if not os.access(out.parent, os.W_OK):
        raise UsageError(f"--out {text!r}: the folder {str(out.parent)!r} is not writable; give a writable path")
    return out


def guarded(args, body, out_words: str = "path") -> int:
    """Run ``body()`` (which writes and returns the line to print) with the shader exports' error rules:
    bad flags exit 2, bad designs / scenes / unwritable outputs 1, each as one line, never a traceback."""
    from ..errors import DesignError
    from ..scene import SceneError
    from .timeline import ExportError

    try:
        line = body()
    except UsageError as error:
        return fail(error, 2)
    except DesignError as error:    # the first problem and how many more (validate lists them all)
        return fail(error)
    except ExportError as error:
        return fail(f"{args.design}: {error}")
    except SceneError as error:
        return fail(error)
    except OSError as error:
        return fail(f"--out {args.out!r}: cannot write ({error.strerror or error}); give a writable {out_words}")
    print(line)
    return 0


def origin_clause(origin, up: str = "y") -> str:
    """What the one line (the command's, the editor's status bar) adds after the files written in a local frame:
    ``; the fog takes positions relative to the world point (...) ...``; nothing in world coordinates. ``up``: the
    up axis of the mesh file the point was taken from (:func:`~fogcore.export.local_frame.units_words`)."""
    return "" if origin is None or is_world(origin) else f"; {input_words(origin, up)}"


def run(args) -> int:
    def body() -> str:
        prefix = check_prefix(args.prefix)
        design = load_design(args.design)
        out = check_out(args.out, args.format)
        origin, up = parse_origin(args)
        files = shader_files(args.format, design, out, args.design, prefix, origin, up)
        write_atomically(files)
        return f"{args.format}: wrote {', '.join(str(p) for p in files)}{origin_clause(origin, up)}"

    return guarded(args, body)
