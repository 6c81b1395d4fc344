"""``fogdesign export mitsuba DESIGN --scene SCENE --out DIR``: a Mitsuba 3 scene that renders the fog.

``DIR`` receives ``scene.xml`` (``mitsuba -m scalar_rgb DIR/scene.xml`` renders it), the
scene's meshes as binary PLY in ``DIR/meshes/`` (positions in scene units, the
:class:`~fogcore.scene.SceneMesh` normals the editor shades by, float vertex
colours, linear RGB, read as the ``vertex_color`` attribute of a diffuse BSDF),
and ``density.vol`` with ``volume.json`` baked over the scene's bounds. The
fog is a ``heterogeneous`` medium: sigma_t = the grid (the baked K, 1/scene
unit, ``scale`` 1), albedo = the design's fog colour, isotropic phase; it fills a ``cube`` with a ``null`` BSDF over the bounds. Every mesh
and, when its eye is inside the box, the camera lie in it. The camera is the
scene's (perspective, vertical field of view), the sun a ``directional``
emitter, the sky a ``constant`` emitter, both as :mod:`~fogcore.export.daylight` matches them to the editor's
shading; the meshes' diffuse BSDF is ``twosided`` (shaded on both sides, as Blender and the editor draw
them: a mesh's faces wound the other way rendered black).

Far from the world origin (a georeferenced scene), every position (the PLY vertices, the camera, the fog's
box) is written relative to :func:`~fogcore.export.local_frame.local_origin`, which the XML's comment, the
``volume.json`` and the command's line name: Mitsuba computes in float32, 0.5 m steps at 5e6.

What it cannot carry: the in-scattering glow (the path tracer computes its own
scattering from the sun and sky instead), the design's distances and max
opacity, and any animation beyond the one baked time.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..overwrite import check_replaceable, has_header
from .cli_common import add_scene_bake_arguments, bake_with_progress, check_out_folder, guarded, scene_bake_inputs
from .daylight import sky_radiance, sun_irradiance
from .extent import scene_bake_box, scene_box_clause
from .grid import cells_text
from .local_frame import frame_clause, is_world, local_camera, local_origin, origin_words

CLI_VARIANT = "scalar_rgb"
"""The variant the printed ``mitsuba -m ...`` command names: the CLI's default (llvm_ad_rgb) JITs through the
system's libLLVM, and Debian 12's LLVM 15 cannot select the ``fminimum`` it emits (``LLVM ERROR``, exit 250)."""


THREADS_NOTE = "a -t of 1 or 2 threads hangs Mitsuba 3.9.1 as it writes the EXR: leave -t out or give 3 or more"
"""Said after the printed command: Mitsuba 3.9.1's ``mitsuba`` renders, then waits forever in OpenEXR's
``OutputFile::writePixels`` (an IlmThread semaphore no thread is left to post) with ``-t 1`` or ``-t 2``, on
any scene (an empty one too), leaving a 0-byte .exr; its default (cores + 1) and 3 or more work, and so do
a PFM film and Python's ``mi.render`` after ``drjit.set_thread_count(1)``."""

def render_hint(xml) -> str:
    """``render it with: mitsuba -m scalar_rgb XML (the threads note)``: what the command line prints after
    an export and the editor's status bar says (the path quoted for a shell)."""
    import shlex

    return f"render it with: mitsuba -m {CLI_VARIANT} {shlex.quote(str(xml))} ({THREADS_NOTE})"


XML_MARK = "<!-- fogdesign:"
"""How the comment on the second line of an exported ``scene.xml`` starts (how a re-export knows its own)."""


def write_ply(path: Path, positions: np.ndarray, normals: np.ndarray, indices: np.ndarray, colors: np.ndarray) -> None:
    """Binary little-endian PLY: float x y z (scene units), float nx ny nz (unit), float r g b (linear) per vertex,
    uint8-count int faces. Mitsuba's PLY loader shades by the file's vertex normals when it has them (its
    ``face_normals`` left false); without them it made its own, smooth across every shared vertex."""
    n, m = len(positions), len(indices)
    names = ("x", "y", "z", "nx", "ny", "nz", "r", "g", "b")
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {n}\n" + "".join(f"property float {c}\n" for c in names)
              + f"element face {m}\nproperty list uchar int vertex_indices\nend_header\n")
    vertices = np.empty(n, dtype=[(c, "<f4") for c in names])
    for columns, values in ((names[:3], positions), (names[3:6], normals), (names[6:], colors)):
        for i, c in enumerate(columns):
            vertices[c] = values[:, i]
    faces = np.empty(m, dtype=[("n", "u1"), ("v", "<i4", 3)])
    faces["n"], faces["v"] = 3, indices
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(vertices.tobytes())
        f.write(faces.tobytes())


def xml_comment(text: str) -> str:
    """``<!-- text -->`` that stays well-formed XML whatever ``text`` holds (a design's name): a comment may
    hold no ``--`` and may not end in ``-``."""
    while "--" in text:
        text = text.replace("--", "-")
    return f"<!-- {text.rstrip('-')} -->"


def _v(values) -> str:
    return ", ".join(f"{float(v):.9g}" for v in values)


def _matrix(m) -> str:
    return " ".join(f"{float(v):.9g}" for v in np.asarray(m).ravel())


def scene_xml(scene, design, grid, camera, size, spp: int, mesh_files, origin=(0.0, 0.0, 0.0)) -> str:
    """The Mitsuba 3 XML (version 3.0.0) of ``scene`` with the fog of ``grid`` read from density.vol.

    ``grid`` and ``camera`` are the world's; the XML places them relative to the world point ``origin``
    (:mod:`~fogcore.export.local_frame`, as the meshes' PLY files are written) and its comment says so when
    that is not the world origin."""
    grid, camera = grid.shifted(origin), local_camera(camera, origin)
    lo, hi = grid.lo, grid.hi
    inside = bool(np.all(camera.eye > lo) and np.all(camera.eye < hi))
    cube = np.eye(4)
    cube[:3, :3] = np.diag((hi - lo) / 2)
    cube[:3, 3] = (lo + hi) / 2
    sun = scene.sun
    from .volume import LIMITS

    lines = [
        '<scene version="3.0.0">',
        "    " + xml_comment(f'fogdesign: {design.name or "the fog"} baked on {cells_text(grid.resolution)}; '
                        f'cannot carry: {"; ".join(LIMITS)}'
                        + ("" if is_world(origin) else f"; {origin_words(origin, scene.up)}")),
        '    <integrator type="volpath"><integer name="max_depth" value="8"/></integrator>',
        '    <medium type="heterogeneous" id="fog">',
        '        <volume name="sigma_t" type="gridvolume">',
        '            <string name="filename" value="density.vol"/>',
        f'            <transform name="to_world"><matrix value="{_matrix(grid.box_to_world())}"/></transform>',
        '        </volume>',
        f'        <rgb name="albedo" value="{_v(design.fog_color)}"/>',
        '        <float name="scale" value="1"/>',
        '        <phase type="isotropic"/>',
        '    </medium>',
        '    <sensor type="perspective">',
        '        <string name="fov_axis" value="y"/>',
        f'        <float name="fov" value="{camera.fov_y:.9g}"/>',
        f'        <float name="near_clip" value="{camera.near:.9g}"/>',
        f'        <float name="far_clip" value="{camera.far:.9g}"/>',
        f'        <transform name="to_world"><lookat origin="{_v(camera.eye)}" target="{_v(camera.target)}" '
        f'up="{_v(camera.up)}"/></transform>',
        f'        <sampler type="independent"><integer name="sample_count" value="{spp}"/></sampler>',
        f'        <film type="hdrfilm"><integer name="width" value="{size[0]}"/>'
        f'<integer name="height" value="{size[1]}"/><rfilter type="gaussian"/></film>',
        *(['        <ref name="medium" id="fog"/>'] if inside else []),
        '    </sensor>',
        '    <emitter type="directional">',
        f'        <vector name="direction" value="{_v(-sun.direction)}"/>',
        f'        <rgb name="irradiance" value="{_v(sun_irradiance(sun))}"/>',
        '    </emitter>',
        f'    <emitter type="constant"><rgb name="radiance" value="{_v(sky_radiance(scene))}"/></emitter>',
        '    <shape type="cube">',
        f'        <transform name="to_world"><matrix value="{_matrix(cube)}"/></transform>',
        '        <bsdf type="null"/>',
        '        <ref name="interior" id="fog"/>',
        '    </shape>',
    ]
    for mesh_file in mesh_files:
        lines += [
            '    <shape type="ply">',
            f'        <string name="filename" value={quoteattr(mesh_file)}/>',
            '        <bsdf type="twosided"><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance">'
            '<string name="name" value="vertex_color"/></texture></bsdf></bsdf>',
            '        <ref name="exterior" id="fog"/>',
            '    </shape>',
        ]
    lines.append("</scene>")
    return "\n".join(lines) + "\n"


def write_mitsuba(design, scene, out_dir, *, camera=None, resolution=(128, 128, 128), t: float = 0.0,
                  size=(800, 600), spp: int = 64, progress=None, cancel=None, design_file=None) -> list[Path]:
    """Write ``scene.xml``, ``meshes/*.ply``, ``density.vol`` and ``volume.json`` into ``out_dir``.

    ``camera``: the name of one of the scene's cameras, None for its default, or a
    :class:`~fogcore.scene.Camera` (the editor's view); ``resolution``: (nx, ny, nz) cells over the scene's
    bounds (an axis on which the scene is flat grown to hold the fog, :func:`~fogcore.export.extent.scene_bake_box`); ``t``: the time baked, seconds; ``progress(done, total)`` after each slab; ``cancel()`` polled
    before each slab (true: :class:`~fogcore.export.volume.Cancelled`, nothing written); ``design_file``: the
    design's file as ``volume.json``'s ``"design"`` records it (None, written null: a design never saved).

    The meshes and the XML are staged in a temporary folder beside them and renamed at the end, after the
    volume (itself atomic); on any failure nothing new is left. A ``scene.xml`` or ``meshes`` there that an
    earlier export did not write, or a volume file its ``volume.json`` does not list, is
    :class:`~fogcore.errors.UsageError` before anything is written (:mod:`fogcore.overwrite`).
    """
    import os
    import shutil
    import tempfile

    from .grid import BakeGrid
    from .volume import export_volume

    out_dir = Path(out_dir)
    cam = scene.camera(camera)
    grid = BakeGrid(tuple(map(tuple, scene_bake_box(design, [t], scene)[0])), resolution)
    origin = local_origin(scene.bounds)
    earlier = ["scene.xml", "meshes"] if has_header(out_dir / "scene.xml", XML_MARK) else []
    check_replaceable(out_dir, ["scene.xml", "meshes"], earlier)
    created = not out_dir.exists()
    out_dir.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".mitsuba-", dir=out_dir))
    written: list[Path] = []
    try:
        (stage / "meshes").mkdir()
        names = []
        for i, mesh in enumerate(scene.meshes):
            name = f"meshes/{i:02d}_{''.join(c if c.isalnum() or c in '-_' else '_' for c in mesh.name)}.ply"
            write_ply(stage / name, mesh.positions - origin, mesh.normals, mesh.indices, mesh.colors)
            names.append(name)
        (stage / "scene.xml").write_text(scene_xml(scene, design, grid, cam, size, spp, names, origin),
                                         encoding="utf-8")
        written = export_volume(design, out_dir, grid, [t], formats=("vol",), progress=progress, cancel=cancel,
                                design_file=design_file, serves="scene.xml", origin=origin, up=scene.up)
        if (out_dir / "meshes").exists():
            shutil.rmtree(out_dir / "meshes")
        os.replace(stage / "meshes", out_dir / "meshes")
        os.replace(stage / "scene.xml", out_dir / "scene.xml")
    except BaseException:
        for f in written:
            f.unlink(missing_ok=True)
        shutil.rmtree(stage, ignore_errors=True)
        if created and not any(out_dir.iterdir()):
            out_dir.rmdir()
        raise
    stage.rmdir()
    return [out_dir / "scene.xml", out_dir / "meshes", *written]


# --- command line ---------------------------------------------------------------
def add_arguments(p) -> None:
    add_scene_bake_arguments(p, "DIR", "folder for scene.xml, meshes/, density.vol (created if missing; a file of the "
                                       "same name is replaced only if an earlier export wrote it)")


def run(args) -> int:
    return guarded(_run, args)


def _run(args) -> int:
    out, t, resolution, design, scene = scene_bake_inputs(args, check_out_folder)
    bake_with_progress(args.design, lambda progress: write_mitsuba(
        design, scene, out, camera=args.camera, resolution=resolution, t=t, progress=progress,
        design_file=args.design))
    print(f"{out / 'scene.xml'}: Mitsuba 3 scene with {len(scene.meshes)} meshes and the fog in density.vol"
          f" ({cells_text(resolution)}){scene_box_clause(design, [t], scene)}; {frame_clause(scene.bounds, scene.up)}{render_hint(out / 'scene.xml')}")
    return 0
