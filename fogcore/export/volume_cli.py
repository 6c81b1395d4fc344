"""``fogdesign export volume DESIGN --out DIR``: the command-line face of :mod:`fogcore.export.volume`."""
from __future__ import annotations


from .cli_common import (add_design_arguments, bake_with_progress, check_out_folder, guarded, load_design,
                         read_times_and_resolution)
from .grid import BakeGrid, GridError, cells_text, grid_resolution, parse_bounds


def add_arguments(p) -> None:
    add_design_arguments(p, scene_required=False)
    p.add_argument("--out", required=True, metavar="DIR", help="folder to write into (created if missing; a file of the same name "
                                                            "is replaced only if an earlier export wrote it)")
    p.add_argument("--bounds", metavar="x0,y0,z0,x1,y1,z1",
                   help="the box to bake, scene units (default: the scene's bounds with --scene, an axis on which "
                        "the scene is flat given the fog's extent or 25%% of the scene's size; else the box of the "
                        "design's fog denser than 1%% of its peak)")
    p.add_argument("--format", metavar="LIST", default="npy,vol,vdb",
                   help="the grid's files to write, any of npy (numpy), vol (Mitsuba), vdb (OpenVDB: Blender, Houdini) "
                        "joined by commas (default: all three; volume.json is always written)")


def parse_formats(text: str) -> tuple[str, ...]:
    """``"vdb"`` -> ("vdb",); ``"npy,vol"`` -> ("npy", "vol"), in :data:`~fogcore.export.volume.FORMATS`' order;
    :class:`~fogcore.export.grid.GridError` (exit 2) naming the choices for an unknown or empty one."""
    from .volume import FORMATS

    asked = [part.strip().lower() for part in str(text).split(",")]
    unknown = [part for part in asked if part not in FORMATS]
    if unknown or not asked:
        raise GridError(f"--format {text!r}: give any of {', '.join(FORMATS)} joined by commas, e.g. vdb or npy,vol")
    return tuple(fmt for fmt in FORMATS if fmt in asked)


def default_bounds(design, times, scene_path=None, design_file="the design", up=None):
    """:func:`~fogcore.export.extent.default_box` for the command line: the scene loaded from
    ``scene_path`` (its mesh's up axis ``up``, see :func:`~fogcore.scene.load_scene`), and a design
    that fills space told to give --bounds or --scene: ((2, 3) box, note), the note saying how the box of a
    flat scene grew ("" for any other)."""
    from .extent import UnboundedError, default_box

    if scene_path is not None:
        from ..scene import load_scene
        from ..scene_flags import note_up

        scene = load_scene(scene_path, up=up)
        note_up(scene)                  # a z-up STL read y up bakes a box on its side
        return default_box(design, times, scene)
    try:
        return default_box(design, times)
    except UnboundedError as error:
        raise UnboundedError(f"{design_file}: {error}, so the design has no box of its own to bake; "
                             "give --bounds x0,y0,z0,x1,y1,z1 or --scene SCENE") from None


def run(args) -> int:
    return guarded(_run, args)


def _run(args) -> int:
    from ..scene_flags import check_up
    from .extent import flat_clause
    from .volume import export_volume

    check_up(args)
    times, resolution = read_times_and_resolution(args)
    formats = parse_formats(args.format)
    out = check_out_folder(args.out)
    bounds = parse_bounds(args.bounds) if args.bounds is not None else None     # (--bounds= is a bad box too)
    design = load_design(args.design)
    bounds, note = (bounds, "") if bounds is not None else default_bounds(design, times, args.scene, args.design,
                                                                          args.up)
    grid = BakeGrid(tuple(map(tuple, bounds)), grid_resolution(bounds, resolution))
    files = bake_with_progress(args.design, lambda progress: export_volume(
        design, out, grid, times, formats=formats, design_file=args.design, progress=progress))
    print(f"{out}: {cells_text(grid.resolution)}, {len(times)} time step{'s' if len(times) != 1 else ''}, "
          f"{len(files)} files ({', '.join(f.name for f in files[:4])}{', ...' if len(files) > 4 else ''})"
          f"{flat_clause(grid.bounds, note)}")
    return 0
