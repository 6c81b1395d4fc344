"""``fogdesign render`` and ``fogdesign bench``: the renderer on the command line.

Registered by :func:`fogcore.cli.build_parser` through :func:`register`. Bad input
is one line on stderr naming the file or flag and how to fix it, never a traceback:
exit status 2 for a bad flag (a malformed value, an unusable output path), 1 for a
design or scene that does not load or an output that cannot be written
(:class:`fogcore.errors.UsageError`).
"""
from __future__ import annotations

import json
import math
import re
import sys
from dataclasses import replace
from pathlib import Path

from ..errors import UsageError
from ..families.base import MAX_LENGTH
from ..format_fields import MAX_TIME
from ..overwrite import CREATOR, check_replaceable, record_files
from ..scene_flags import add_scene_flags, check_up
from .settings import MAX_FOG_SIZE, RenderSettings

MAX_IMAGE_SIDE = 8192
AUX_FILES = ("aux.json", "fog_world.npy", "fog_transmittance.npy", "eye.npy")
"""What ``--aux DIR`` writes: the record (what the arrays are, which a re-render may replace), then the arrays."""
AUX_NOTES = {"fog_world.npy": "float32 (h, w, 3) at the fog texture's size, row 0 = top: the world point each "
                              "texel's ray hit (scene units), NaN for the sky",
             "fog_transmittance.npy": "float32 (h, w): the fog's transmittance f at those texels",
             "eye.npy": "float32 (3,): the eye, scene units"}
_SIZE = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")


def parse_size(text: str, flag: str, limit: int, allow_full: bool = False):
    """``"800x600"`` -> (800, 600); ``"full"`` -> "full" where allowed."""
    if allow_full and text.strip().lower() == "full":
        return "full"
    match = _SIZE.match(text)
    if not match:
        extra = " or full" if allow_full else ""
        raise UsageError(f"{flag} {text!r}: give WIDTHxHEIGHT, e.g. 800x600{extra}")
    w, h = int(match.group(1)), int(match.group(2))
    if not (1 <= w <= limit and 1 <= h <= limit):
        raise UsageError(f"{flag} {text!r}: each side must be between 1 and {limit}")
    return w, h


def add_view_arguments(p) -> None:
    """The flags that say what to draw and how, shared by ``render`` and ``animate``:
    DESIGN, --scene, --up, --camera, --size, --method, --fog-size, --aa, --no-bilateral, --view, --slice."""
    p.add_argument("design", metavar="DESIGN", help="fog design file (.json), or 'none' for no fog")
    add_scene_flags(p, required=True)
    p.add_argument("--camera", metavar="NAME", help="a camera of the scene (default: the scene's default)")
    p.add_argument("--size", default="800x600", metavar="WxH", help="image size (default 800x600)")
    p.add_argument("--method", default="texture", metavar="METHOD",
                   help="pixel | adaptive | texture | vertex | march-N (default texture)")
    p.add_argument("--fog-size", default="512x512", metavar="WxH|full", help="fog texture size (default 512x512)")
    p.add_argument("--aa", action="store_true", help="average the depth map down to the fog size (paper 4.3)")
    p.add_argument("--no-bilateral", action="store_true", help="plain bilinear upsampling of the fog texture")
    p.add_argument("--view", default="final", metavar="VIEW",
                   help="final | transmittance | optical_depth | density_slice | scene (default final)")
    p.add_argument("--slice", metavar="AXIS=VALUE",
                   help="the density slice's plane, e.g. y=2.5 or x=-40 (scene units; default y=0; "
                        "--view density_slice only)")


def register(subparsers) -> None:
    """Add the ``render`` and ``bench`` subcommands to ``fogdesign``'s parser (``animate`` is
    :mod:`fogcore.render.animate_cli`'s, which reuses this module's flags)."""
    p = subparsers.add_parser("render", help="render a design over a scene into a PNG",
                              description="Render DESIGN over SCENE with the fog renderer (headless EGL).")
    add_view_arguments(p)
    p.add_argument("--time", default="0", metavar="T", help="time in seconds (animation and wind)")
    p.add_argument("--out", required=True, metavar="IMAGE.png", help="the PNG to write")
    p.add_argument("--aux", metavar="DIR", help="also write fog_world.npy, fog_transmittance.npy, eye.npy and "
                                                "aux.json (what they are) here (created if missing)")
    p.set_defaults(run=_cmd_render)

    b = subparsers.add_parser("bench", help="the paper's Table 1 on this machine",
                              description="Frame rates of the fog methods on the countryside scene.")
    b.add_argument("--json", metavar="FILE", help="also write the records as JSON")
    b.add_argument("--quick", action="store_true", help="a small smoke subset (seconds)")
    add_scene_flags(b, required=False, help="scene JSON or mesh file (default: the bundled countryside)")
    b.set_defaults(run=_cmd_bench)


def _fail(message: str) -> int:
    print(f"fogdesign: {message}", file=sys.stderr)
    return 1


def _cmd_render(args) -> int:
    return guarded(_render, args)


def guarded(body, args) -> int:
    """``body(args)``, its bad input turned into one line on stderr: 2 for a bad flag
    (:class:`UsageError`), 1 for a design, scene, renderer or file that fails."""
    from ..errors import DesignError

    try:
        return body(args)
    except UsageError as error:
        print(f"fogdesign: {error}", file=sys.stderr)
        return 2
    except DesignError as error:
        return _fail(str(error))
    except Exception as error:  # SceneError, RenderError, OSError: all one line
        from ..scene import SceneError
        from .context import RenderError

        if isinstance(error, (SceneError, RenderError, OSError)):
            return _fail(" ".join(str(error).split()))
        raise


def parse_time(text: str, flag: str) -> float:
    """A number of seconds within the format's times (+-MAX_TIME) from ``text``, else :class:`UsageError`
    naming ``flag`` (beyond them the wind's displacement overflowed)."""
    try:
        t = float(text)
    except ValueError:
        raise UsageError(f"{flag} {text!r}: give a number of seconds, e.g. 2.5") from None
    if not math.isfinite(t):
        raise UsageError(f"{flag} {text!r}: give a finite number of seconds, e.g. 2.5 "
                         f"(a negative one as {flag}=-2.5)")
    if abs(t) > MAX_TIME:
        raise UsageError(f"{flag} {text!r}: give a time within -{MAX_TIME:g} and {MAX_TIME:g} seconds")
    return t


_SLICE = re.compile(r"^\s*([xyzXYZ])\s*=\s*(\S+)\s*$")


def parse_slice(text: str | None, view: str) -> tuple[str, float]:
    """``--slice`` ("y=2.5") -> (axis, value); (y, 0) when not given; UsageError if malformed, beyond the
    format's lengths, or given for a view other than the density slice (where it would do nothing)."""
    if text is None:
        return "y", 0.0
    if view != "density_slice":
        raise UsageError(f"--slice {text!r}: it places the density slice; add --view density_slice")
    match = _SLICE.match(text)
    try:
        value = float(match.group(2)) if match else math.nan
    except ValueError:
        value = math.nan
    if not match or not math.isfinite(value):
        raise UsageError(f"--slice {text!r}: give AXIS=VALUE, an axis x, y or z and a number, e.g. y=2.5")
    if abs(value) > MAX_LENGTH:
        raise UsageError(f"--slice {text!r}: give a value within -{MAX_LENGTH:g} and {MAX_LENGTH:g}")
    return match.group(1).lower(), value


def view_settings(args):
    """(size, RenderSettings) from the flags of :func:`add_view_arguments`; UsageError if one is bad."""
    size = parse_size(args.size, "--size", MAX_IMAGE_SIDE)
    fog_size = parse_size(args.fog_size, "--fog-size", MAX_FOG_SIZE, allow_full=True)
    try:
        settings = RenderSettings(method=args.method, fog_size=fog_size, aa=args.aa,
                                  bilateral=not args.no_bilateral, view=args.view)
    except ValueError as error:
        flag = "--method" if "method" in str(error) else "--view" if "view" in str(error) else "--fog-size"
        raise UsageError(f"{flag}: {error}") from None
    axis, value = parse_slice(args.slice, settings.view)
    return size, replace(settings, slice_axis=axis, slice_value=value)


def load_inputs(args):
    """(design or None, scene, camera) named by DESIGN, --scene and --camera."""
    from ..export.cli_common import load_design
    from ..scene_flags import scene_of

    design = None if args.design.lower() == "none" else load_design(args.design)
    scene = scene_of(args)
    return design, scene, scene.camera_flag(args.camera)


def what_text(design, settings, size) -> str:
    """``texture fog 512x512 aa``: the method and fog size (adaptive: its lattice) a frame was drawn with;
    ``aa`` only where the depth map was averaged (the texture and march methods: the others ignore --aa)."""
    if design is None or settings.view == "scene":
        return "no fog"
    if settings.method == "pixel":
        grid = ""
    else:
        grid = (" lattice " if settings.method == "adaptive" else " fog ") + _size_text(settings.resolved_fog_size(size))
    averaged = settings.aa and (settings.method == "texture" or settings.march_steps is not None)
    return f"{settings.method}{grid}{' aa' if averaged else ''}"


def _render(args) -> int:
    size, settings = view_settings(args)
    t = parse_time(args.time, "--time")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise UsageError(f"--out {args.out!r}: the image is written as PNG; give a name ending in .png")
    if out.is_dir():
        raise UsageError(f"--out {args.out!r}: is a folder; give the name of the PNG file to write")
    if not out.parent.exists():
        raise UsageError(f"--out {args.out!r}: folder {str(out.parent)!r} does not exist; create it first")
    aux_dir = Path(args.aux) if args.aux else None
    if aux_dir is not None:
        if aux_dir.exists() and not aux_dir.is_dir():
            raise UsageError(f"--aux {args.aux!r}: is a file; give a folder (it is created if missing)")
        check_replaceable(aux_dir, AUX_FILES, record_files(aux_dir, "aux.json"))

    design, scene, camera = load_inputs(args)

    import numpy as np

    from .context import create_context, release_context
    from ..atomic import write_whole
    from .recording import write_png
    from .renderer import FogRenderer

    ctx = create_context()
    renderer = FogRenderer(ctx)
    try:
        renderer.set_scene(scene)
        renderer.set_design(design)
        renderer.render(camera, size, settings, t=t)
        image = renderer.read_image()
        aux = renderer.read_aux() if aux_dir is not None else None
    finally:
        renderer.release()
        release_context(ctx)
    try:
        write_png(out, image)
    except OSError as error:
        raise OSError(f"--out {args.out!r}: cannot write it ({error.strerror or error}); "
                      "give a path in a folder you can write to") from None
    if aux is not None:
        try:
            aux_dir.mkdir(parents=True, exist_ok=True)
            for name in AUX_FILES[1:]:
                array = aux[name[:-len(".npy")]].astype(np.float32)
                write_whole(aux_dir / name, lambda stream: np.save(stream, array))
            record = json.dumps({"creator": CREATOR, "files": list(AUX_FILES[1:]), "arrays": AUX_NOTES}, indent=2) + "\n"
            write_whole(aux_dir / AUX_FILES[0], lambda stream: stream.write(record.encode("utf-8")))
        except OSError as error:
            raise OSError(f"--aux {args.aux!r}: cannot write there ({error.strerror or error}); "
                          "give a folder you can write to") from None
    what = what_text(design, settings, size)
    print(f"{out}: {size[0]}x{size[1]}, {what}, {renderer.last_frame_ms:.1f} ms")
    return 0


def _size_text(size) -> str:
    return f"{size[0]}x{size[1]}"


def _cmd_bench(args) -> int:
    return guarded(_bench, args)


def _bench(args) -> int:
    check_up(args)
    if args.json:
        target = Path(args.json)
        if target.is_dir():
            raise UsageError(f"--json {args.json!r}: is a folder; give the name of the JSON file to write")
        if not target.parent.exists():
            raise UsageError(f"--json {args.json!r}: folder {str(target.parent)!r} does not exist; create it first")
    from . import bench

    try:
        bench.main(json_path=args.json, quick=args.quick, scene_path=args.scene, up=args.up)
    except OSError as error:        # the scene's own read errors are SceneError: this is the JSON at the end
        raise OSError(f"--json {args.json!r}: cannot write it ({error.strerror or error}); "
                      "give a path in a folder you can write to") from None
    return 0
