"""The ``--scene`` and ``--up`` flags of the subcommands that draw or fit to a scene.

``--up z`` says that the mesh file is z up (its ground is the xy plane, as CAD tools and most STL
and PLY exporters write it): :func:`fogcore.scene.load_scene` turns it to the y-up world the fog
lives in. With a scene JSON it overrides the file's ``"up"``.
"""
from __future__ import annotations

import sys

from .errors import UsageError
from .scene import UP_AXES, Scene, load_scene

UP_HELP = ("the mesh file's up axis: y (glTF's, the default) or z (CAD tools, most STL and PLY "
           "exporters: the ground is the xy plane); overrides a scene JSON's \"up\"")


def add_scene_flags(p, *, required: bool, help: str = "scene JSON or mesh file", default=None) -> None:
    """Add ``--scene SCENE`` and ``--up y|z`` to the argparse parser ``p``."""
    p.add_argument("--scene", required=required, default=default, metavar="SCENE", help=help)
    p.add_argument("--up", choices=UP_AXES, help=UP_HELP)


def check_up(args) -> None:
    """A :class:`~fogcore.errors.UsageError` (exit 2) for ``--up`` without ``--scene``: it says how a
    mesh file is turned, and would otherwise be dropped (or turn the bundled scene a command opens)."""
    if args.up is not None and args.scene is None:
        raise UsageError(f"--up {args.up}: says which axis of the --scene mesh is up; give --scene MESH with it")


def scene_of(args) -> Scene:
    """The scene ``--scene`` and ``--up`` name (SceneError for a file that does not load); its
    :attr:`~fogcore.scene.Scene.notes` (a texture or material file it names that is not there) and
    :attr:`~fogcore.scene.Scene.up_hint` (an STL or PLY read y up unasked) go to the standard error,
    one line each, and the command goes on."""
    scene = load_scene(args.scene, up=args.up)
    for note in scene.notes:
        print(f"fogdesign: note: {note}", file=sys.stderr)
    note_up(scene)
    return scene


def note_up(scene: Scene) -> None:
    """The scene's :attr:`~fogcore.scene.Scene.up_hint` (an STL or PLY read y up, no ``--up`` and no
    scene JSON ``"up"``) on the standard error, with the command line's fix; nothing where it has none."""
    if scene.up_hint:
        json_fix = f' (or write "up": "z" in {scene.source})' if scene.source != scene.mesh_source else ""
        print(f"fogdesign: note: {scene.up_hint}: if the model lies on its side, give --up z{json_fix}",
              file=sys.stderr)
