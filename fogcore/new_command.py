"""``fogdesign new``: a design file from a preset, fitted to a scene (registered by :mod:`fogcore.cli`).

    fogdesign new --list
    fogdesign new --preset NAME [--scene SCENE [--up z]] --out DESIGN.json

Exit status 0 on success, 1 for a scene that does not load or a file that cannot be
written, 2 for bad flags (an unknown preset, --preset without --out, an --out that is a
folder or in a folder that does not exist).
"""
from __future__ import annotations

import sys
from pathlib import Path

from .errors import DesignError
from .scene_flags import add_scene_flags, check_up, scene_of


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "new", help="write a new design from a preset, fitted to a scene",
        description="Write a new fog design from a preset, fitted to SCENE's size and height "
                    "(without --scene: as authored, for the bundled 200 m countryside).")
    p.add_argument("--list", action="store_true", help="list the presets, one a line, name first")
    p.add_argument("--preset", metavar="NAME", help="the preset to start from (see --list)")
    add_scene_flags(p, required=False, help="scene JSON or mesh file to fit the fog to")
    p.add_argument("--out", metavar="DESIGN.json", help="the design file to write")
    p.set_defaults(run=_cmd_new, parser=p)


def _cmd_new(args) -> int:
    from . import io
    from .presets import PRESETS, REFERENCE_BOUNDS, instantiate

    if args.list:
        for preset in PRESETS.values():
            print(f"{preset.name}\t{preset.title}: {preset.summary}")
        return 0
    if args.preset is None or args.out is None:
        args.parser.error("give --preset NAME and --out DESIGN.json (or --list)")
    if args.preset not in PRESETS:
        args.parser.error(f"--preset {args.preset!r}: no such preset; choose one of {', '.join(PRESETS)}")
    out = Path(args.out)
    if out.is_dir():
        args.parser.error(f"--out {args.out!r}: is a folder; give the design file to write")
    if not out.parent.is_dir():
        args.parser.error(f"--out {args.out!r}: the folder {str(out.parent)!r} does not exist; create it first")
    check_up(args)
    bounds, eye = REFERENCE_BOUNDS, None
    if args.scene is not None:
        from .scene import SceneError

        try:
            scene = scene_of(args)
        except SceneError as error:
            print(f"fogdesign: {error}", file=sys.stderr)
            return 1
        bounds, eye = scene.bounds, scene.camera().eye
    try:
        design = instantiate(args.preset, bounds, eye)
    except DesignError as error:               # a scene too large for the format's bounds
        print(f"fogdesign: {args.scene}: {error}", file=sys.stderr)
        return 1
    try:
        io.save(design, args.out)
    except OSError as error:
        print(f"fogdesign: {args.out}: cannot write the design ({error.strerror or error}); "
              "give --out a path in a folder you can write", file=sys.stderr)
        return 1
    print(f"{args.out}: {design.name!r} fitted to {args.scene or 'the bundled countryside'}")
    return 0
