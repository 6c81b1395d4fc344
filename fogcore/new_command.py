"""``fogdesign new`` and ``fogdesign fit``: a design file made for a scene (registered by :mod:`fogcore.cli`).

    fogdesign new --list
    fogdesign new [--preset NAME] [--scene SCENE [--up z]] --out DESIGN.json
    fogdesign fit DESIGN --scene SCENE [--up z] --out FITTED.json

``new`` writes a preset fitted to the scene (without ``--preset``, the starter File > New opens: a light
haze and some ground fog, :func:`fogcore.presets.starter`); ``fit`` writes DESIGN moved and rescaled until its fog
fills the scene, as the editor's Design > Fit to Scene does (:func:`fogcore.fit.fit_design`; a design
that already fits is written as it is, and the line says so). Exit status 0 on success, 1 for a design
or scene that does not load or a file that cannot be written, 2 for bad flags (an unknown preset,
no --out, an --out that is a folder or in a folder that does not exist).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from .errors import DesignError
from .scene_flags import add_scene_flags, check_up, scene_of


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "new", help="write a new design (a preset, or the editor's File > New starter), fitted to a scene",
        description="Write a new fog design from a preset (without --preset: the starter the editor's File > "
                    "New opens, a light haze and some ground fog), fitted to SCENE's size and height "
                    "(without --scene: as authored, for the bundled 200 m countryside).")
    p.add_argument("--list", action="store_true", help="list the presets, one a line, name first")
    p.add_argument("--preset", metavar="NAME", help="the preset to start from (see --list; default: the starter)")
    add_scene_flags(p, required=False, help="scene JSON or mesh file to fit the fog to")
    p.add_argument("--out", metavar="DESIGN.json", help="the design file to write")
    p.set_defaults(run=_cmd_new, parser=p)
    f = subparsers.add_parser(
        "fit", help="move and rescale a design until its fog fills a scene (Design > Fit to Scene)",
        description="Write DESIGN moved and rescaled until its fog fills SCENE, as the editor's Design > Fit "
                    "to Scene does: positions, lengths, distances and the wind scale with the scene, weights "
                    "the other way. A design that already fits the scene is written as it is.")
    f.add_argument("design", metavar="DESIGN", help="fog design file (.json) to fit")
    add_scene_flags(f, required=True, help="scene JSON or mesh file to fit the fog to")
    f.add_argument("--out", required=True, metavar="FITTED.json", help="the design file to write (may be DESIGN)")
    f.set_defaults(run=_cmd_fit, parser=f)


def _check_out(args) -> None:
    """Exit 2 (through argparse) for an ``--out`` that is a folder or in a folder that does not exist."""
    out = Path(args.out)
    if os.path.isdir(out):      # (Path.is_dir raises for a name too long: that write fails, exit 1, in _write)
        args.parser.error(f"--out {args.out!r}: is a folder; give the design file to write")
    if not out.parent.is_dir():
        args.parser.error(f"--out {args.out!r}: the folder {str(out.parent)!r} does not exist; create it first")


def _loaded_scene(args):
    """The ``--scene`` (and ``--up``) scene, or None after its one line on stderr when it does not load."""
    from .scene import SceneError

    try:
        return scene_of(args)
    except SceneError as error:
        print(f"fogdesign: {error}", file=sys.stderr)
        return None


def _write(design, args) -> bool:
    """Save ``design`` to ``--out``; False after one line on stderr when it cannot be written."""
    from . import io

    try:
        io.save(design, args.out)
    except OSError as error:
        print(f"fogdesign: {args.out}: cannot write the design ({error.strerror or error}); "
              "give --out a path in a folder you can write", file=sys.stderr)
        return False
    return True


def _cmd_new(args) -> int:
    from .presets import PRESETS, REFERENCE_BOUNDS, instantiate, starter

    if args.list:
        for preset in PRESETS.values():
            print(f"{preset.name}\t{preset.title}: {preset.summary}")
        return 0
    if args.out is None:
        args.parser.error("give --out DESIGN.json (and --preset NAME, or none for the starter; or --list)")
    if args.preset is not None and args.preset not in PRESETS:
        args.parser.error(f"--preset {args.preset!r}: no such preset; choose one of {', '.join(PRESETS)}")
    _check_out(args)
    check_up(args)
    bounds, eye = REFERENCE_BOUNDS, None
    if args.scene is not None:
        scene = _loaded_scene(args)
        if scene is None:
            return 1
        bounds, eye = scene.bounds, scene.camera().eye
    try:
        design = instantiate(args.preset, bounds, eye) if args.preset else starter(bounds, eye)
    except DesignError as error:               # a scene too large for the format's bounds
        print(f"fogdesign: {args.scene}: {error}", file=sys.stderr)
        return 1
    if not _write(design, args):
        return 1
    print(f"{args.out}: {design.name!r} fitted to {args.scene or 'the bundled countryside'}")
    return 0


def _cmd_fit(args) -> int:
    from .export.cli_common import load_design
    from .fit import SceneFrame, apply_fit, design_fit, short_view_note

    _check_out(args)
    design = load_design(args.design)          # DesignError: one line, exit 1 (fogcore.cli.main)
    scene = _loaded_scene(args)
    if scene is None:
        return 1
    fit = design_fit(design, scene.bounds)
    if fit is None:
        done = f"{args.design} already fits {args.scene}, written as it is"
    else:
        try:
            design = apply_fit(design, fit)
        except DesignError as error:           # a scene (1e12 units), or a design's fog (1e-150), so far from the
            # other in size that the fitted fog leaves the format's bounds; the line says which sizes
            print(f"fogdesign: {args.design} fitted to {args.scene}: {error}", file=sys.stderr)
            return 1
        done = (f"{args.design} fitted to {args.scene}, {SceneFrame.of(scene.bounds).width:.4g} wide "
                f"(lengths x{fit.horizontal:.4g})")
    if not _write(design, args):
        return 1
    note = short_view_note(design, scene.bounds, "raise the design's max_distance")
    print(f"{args.out}: {done}" + (f"; {note}" if note else ""))
    return 0
