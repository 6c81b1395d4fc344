"""``fogdesign export blender DESIGN --scene SCENE --out FILE.blend``: a Blender file that renders the fog in Cycles.

The .blend holds the scene's meshes (shaded by the normals the editor shades by, :data:`NORMAL_ATTRIBUTE`;
vertex colours into a Principled BSDF without specular, a Lambertian diffuse as Mitsuba's and the editor's),
its camera, a sun and the sky as the world (both as
:mod:`~fogcore.export.daylight` matches them to the editor's shading), and the fog as a Volume
object reading ``density.vdb`` beside the .blend (a relative path, so the two
move together) through a Principled Volume: density = the grid's ``density``
(extinction in 1/scene unit, one Blender unit = one scene unit), colour = the
design's fog colour as the scattering albedo, absorption colour black, so
that the extinction is exactly the baked K. Cycles on the CPU is set up.

Axes: fogdesign is y up, Blender z up; every object gets :data:`Y_UP_TO_Z_UP`
(x, y, z) -> (x, -z, y), the glTF importer's convention, and keeps its data in
fogdesign's coordinates (the VDB's own transform included).

Far from the world origin (a georeferenced scene), those coordinates are relative to
:func:`~fogcore.export.local_frame.local_origin` (the vertices, the camera, the VDB's transform): Cycles and
Blender's objects are float32, 0.5 m steps at 5e6. The note in the file, its scene's ``fogdesign_origin``
property (Blender's axes) and the command's line name that point.

Needs Blender's ``bpy`` module (``pip install '.[blender]' in the fogdesign checkout``); it is
imported only when the format runs.
"""
from __future__ import annotations

import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .cli_common import add_scene_bake_arguments, bake_with_progress, fail, guarded, scene_bake_inputs
from .daylight import sky_radiance, sun_irradiance
from .extent import scene_bake_box, scene_box_clause
from .grid import cells_text
from .local_frame import frame_clause, is_world, local_camera, local_origin, origin_text, origin_words

INSTALL_HINT = "the blender format needs Blender's bpy module: pip install '.[blender]' in the fogdesign checkout (Python 3.11)"
COLOR_ATTRIBUTE = "fogdesign_color"
"""The meshes' colour attribute. Not ``color``: Cycles (Blender 5.0) reads a Color Attribute or Attribute node
naming ``color`` as black, so every mesh rendered with a black base colour, lit only by its specular (a tenth
of Mitsuba's ground); under any other name the same mesh renders its colours."""
NORMAL_ATTRIBUTE = "custom_normal"
"""Where a mesh's normals go: Blender 5's *free* custom normals, a float vector per vertex under this name (what
Geometry Nodes' Set Mesh Normal stores in its Free mode), which Blender and Cycles shade by as given, each face
smooth. The :class:`~fogcore.scene.SceneMesh` normals the editor shades by, in fogdesign's axes: the object's
:data:`Y_UP_TO_Z_UP` turns them with the positions. Without them Blender made its own, smooth across every shared
vertex and angle-weighted; ``normals_split_custom_set_from_vertices`` would store them as 16-bit angles (1e-4 off)."""
Y_UP_TO_Z_UP = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


def import_bpy():
    """``bpy``, or None (the caller prints :data:`INSTALL_HINT`)."""
    try:
        with blender_notices_muted():
            import bpy
    except ImportError:
        return None
    return bpy


@contextmanager
def blender_notices_muted():
    """The process's stdout (file descriptor 1) to the null device for a while: Blender writes its own
    notices there from C (``Unable to initialise audio`` on import, ``Info: Saved as ".x.blend.tmp"``
    naming the hidden temporary), over the one line the command prints. Its errors raise, and stderr stays."""
    sys.stdout.flush()
    kept = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        yield
    finally:
        os.dup2(kept, 1)
        os.close(kept)
        os.close(null)


def add_fog_volume(bpy, vdb_path: str, color, name: str = "fog"):
    """A Volume object reading ``vdb_path`` with a Principled Volume: extinction = the grid, albedo = ``color``."""
    data = bpy.data.volumes.new(name)
    data.filepath = vdb_path
    data.render.clipping = 0.0                      # keep thin fog: Blender drops values below 0.001 by default
    obj = bpy.data.objects.new(name, data)
    obj.matrix_world = _matrix(Y_UP_TO_Z_UP)
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    volume = nodes.new("ShaderNodeVolumePrincipled")
    volume.inputs["Density"].default_value = 1.0
    volume.inputs["Density Attribute"].default_value = "density"
    volume.inputs["Color"].default_value = (*color, 1.0)
    volume.inputs["Absorption Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    out = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(volume.outputs["Volume"], out.inputs["Volume"])
    data.materials.append(material)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def set_up_cycles(bpy, width: int, height: int, samples: int) -> None:
    """Cycles on the CPU, the 'Standard' view (the sRGB curve alone, as the editor's image: Blender's default AgX
    would tone-map it), a box pixel filter, no denoiser."""
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.pixel_filter_type = "BOX"
    scene.cycles.filter_width = 1.0
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"


def set_world_color(bpy, color, strength: float = 1.0) -> None:
    """The world a uniform background of ``color`` (linear RGB radiance) times ``strength``."""
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    background = world.node_tree.nodes["Background"]
    background.inputs["Color"].default_value = (*color, 1.0)
    background.inputs["Strength"].default_value = strength
    bpy.context.scene.world = world


def _matrix(m):
    from mathutils import Matrix

    return Matrix(np.asarray(m).tolist())


def to_blender(v) -> np.ndarray:
    return Y_UP_TO_Z_UP[:3, :3] @ np.asarray(v, float)


def add_scene(bpy, scene, camera_name=None, origin=(0.0, 0.0, 0.0)) -> None:
    """The scene's meshes, its camera (the named or default one, or a :class:`~fogcore.scene.Camera`) and its sun,
    their positions relative to the world point ``origin`` (scene units, fogdesign's axes)."""
    from mathutils import Vector

    for mesh in scene.meshes:
        data = bpy.data.meshes.new(mesh.name)
        data.vertices.add(len(mesh.positions))
        data.vertices.foreach_set("co", (mesh.positions - origin).astype(np.float32).ravel())
        n = len(mesh.indices)
        data.loops.add(3 * n)
        data.loops.foreach_set("vertex_index", mesh.indices.astype(np.int32).ravel())
        data.polygons.add(n)
        data.polygons.foreach_set("loop_start", np.arange(0, 3 * n, 3, dtype=np.int32))
        data.update()
        normals = data.attributes.new(NORMAL_ATTRIBUTE, "FLOAT_VECTOR", "POINT")
        normals.data.foreach_set("vector", mesh.normals.astype(np.float32).ravel())
        colors = data.color_attributes.new(COLOR_ATTRIBUTE, "FLOAT_COLOR", "POINT")
        colors.data.foreach_set("color", mesh.colors.astype(np.float32).ravel())
        material = bpy.data.materials.new(mesh.name)
        material.use_nodes = True
        tree = material.node_tree
        attribute = tree.nodes.new("ShaderNodeVertexColor")
        attribute.layer_name = COLOR_ATTRIBUTE
        principled = tree.nodes["Principled BSDF"]
        tree.links.new(attribute.outputs["Color"], principled.inputs["Base Color"])
        principled.inputs["Specular IOR Level"].default_value = 0.0   # its default adds a glossy layer
        data.materials.append(material)
        obj = bpy.data.objects.new(mesh.name, data)
        obj.matrix_world = _matrix(Y_UP_TO_Z_UP)
        bpy.context.scene.collection.objects.link(obj)
    cam = local_camera(scene.camera(camera_name), origin)
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = np.radians(cam.fov_y)
    data.clip_start, data.clip_end = cam.near, cam.far
    obj = bpy.data.objects.new("camera", data)
    eye = Vector(to_blender(cam.eye).tolist())
    obj.location = eye
    forward = Vector(to_blender(cam.target - cam.eye).tolist())
    obj.rotation_euler = forward.to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.scene.camera = obj
    light = bpy.data.lights.new("sun", "SUN")
    irradiance = sun_irradiance(scene.sun)          # W/m^2: a sun's Strength is its irradiance
    light.energy = float(irradiance.max())
    light.color = tuple(irradiance / max(irradiance.max(), 1e-300))
    sun = bpy.data.objects.new("sun", light)
    sun.rotation_euler = Vector(to_blender(scene.sun.direction).tolist()).to_track_quat("Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(sun)


def add_note(bpy, design, grid, t: float, origin=(0.0, 0.0, 0.0)) -> None:
    """A text block ``fogdesign`` saying what was baked and what the volume cannot carry; for a scene written in
    a local frame, where its origin is (and the scene's ``fogdesign_origin``, that point in Blender's axes)."""
    from .volume import LIMITS

    note = bpy.data.texts.new("fogdesign")
    note.write(f"The fog of {design.name or 'the design'} baked into density.vdb on "
               f"{cells_text(grid.resolution)} at t = {t} s.\nIt cannot carry:\n"
               + "".join(f"- {line}\n" for line in LIMITS))
    if not is_world(origin):
        note.write(f"Far from the origin: {origin_words(origin)} (fogdesign's axes, y up); in Blender's axes "
                   f"(z up) the point is {origin_text(to_blender(origin))}, the scene's property "
                   "'fogdesign_origin'.\n")
        bpy.context.scene["fogdesign_origin"] = to_blender(origin).tolist()


def write_blend(design, scene, out, *, camera=None, resolution=(128, 128, 128), t: float = 0.0,
                size=(800, 600), samples: int = 64, progress=None, cancel=None, design_file=None) -> list[Path]:
    """Bake ``density.vdb`` beside ``out`` and write the .blend there; both appear only once complete.

    ``camera``, ``resolution``, ``t``, ``progress``, ``cancel`` and ``design_file`` as
    :func:`~fogcore.export.mitsuba.write_mitsuba` takes them. ``bpy`` keeps one state per process and crashes when a second thread drives it (or when the
    process exits after a thread other than the main one did): a program with threads of its own, the editor,
    calls :func:`write_blend_apart` instead."""
    bpy = import_bpy()
    if bpy is None:
        raise ImportError(INSTALL_HINT)
    from .grid import BakeGrid
    from .volume import export_volume

    out = Path(out)
    grid = BakeGrid(tuple(map(tuple, scene_bake_box(design, [t], scene)[0])), resolution)
    origin = local_origin(scene.bounds)
    files = export_volume(design, out.parent, grid, [t], formats=("vdb",), progress=progress, cancel=cancel,
                          design_file=design_file, serves=out.name, origin=origin, up=scene.up)
    try:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        add_scene(bpy, scene, camera, origin)
        set_world_color(bpy, sky_radiance(scene))
        add_fog_volume(bpy, "//density.vdb", design.fog_color)
        set_up_cycles(bpy, size[0], size[1], samples)
        add_note(bpy, design, grid, t, origin)
        fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".blend", dir=out.parent)
        os.close(fd)
        bpy.context.preferences.filepaths.save_version = 0      # no .blend1 backup of the temporary
        try:
            with blender_notices_muted():
                bpy.ops.wm.save_as_mainfile(filepath=str(Path(tmp).resolve()), relative_remap=False, compress=True)
            os.replace(tmp, out)
        finally:
            Path(tmp).unlink(missing_ok=True)
    except BaseException:
        for f in files:
            f.unlink(missing_ok=True)
        raise
    return [out, *files]


# --- in a process of its own -------------------------------------------------------
PROGRESS_MARK = "fogdesign-progress"
FILES_MARK = "fogdesign-files"
ERROR_MARK = "fogdesign-error"
OS_ERROR = "oserror"
"""After :data:`ERROR_MARK`: the child could not write; its errno and the system's words follow."""
CANCEL_LINE = b"cancel\n"


def bpy_available() -> bool:
    """Whether ``bpy`` can be imported, found without importing it (it sets up Blender in the process)."""
    from importlib.util import find_spec

    return find_spec("bpy") is not None


def write_blend_apart(design, scene, out, *, camera=None, resolution=(128, 128, 128), t: float = 0.0,
                      progress=None, cancel=None, design_file=None) -> list[Path]:
    """:func:`write_blend` in a child Python process (:func:`_child`), so that ``bpy`` runs on that process's
    main thread and a crash of Blender's takes only the child down.

    The arguments go to the child pickled on its stdin; it reports each slab on stdout, and a ``cancel()``
    that turns true sends it :data:`CANCEL_LINE` (its bake then stops before the next slab and writes
    nothing: :class:`~fogcore.export.volume.Cancelled` here). A write that failed in the child is OSError
    here (its errno and words: the caller names the place); any other failure RuntimeError with its one line
    (a refused overwrite, :data:`INSTALL_HINT`)."""
    import json
    import pickle
    import queue
    import subprocess
    import threading

    root = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")])))
    child = subprocess.Popen([sys.executable, "-c", "from fogcore.export.blender import _child; _child()"],
                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    lines: queue.Queue = queue.Queue()
    errors: list[bytes] = []
    def read_lines():                                # None: the child closed its stdout (it is ending)
        for line in child.stdout:
            lines.put(line)
        lines.put(None)
    readers = [threading.Thread(target=read_lines, daemon=True),
               threading.Thread(target=lambda: errors.extend(child.stderr), daemon=True)]
    for reader in readers:
        reader.start()
    cancelled, files = False, []
    try:
        arguments = pickle.dumps((design, scene, str(out), camera, tuple(resolution), float(t),
                                  None if design_file is None else str(design_file)))
        child.stdin.write(len(arguments).to_bytes(8, "little") + arguments)
        child.stdin.flush()
        while True:
            try:
                line = lines.get(timeout=0.05)
            except queue.Empty:
                line = b""
            if line is None:
                break
            words = line.decode("utf-8", "replace").split()
            if progress is not None and len(words) == 3 and words[0] == PROGRESS_MARK:
                progress(int(words[1]), int(words[2]))
            if words[:1] == [FILES_MARK]:
                files = json.loads(line.decode("utf-8").split(" ", 1)[1])
            if not cancelled and cancel is not None and cancel():
                cancelled = True
                child.stdin.write(CANCEL_LINE)
                child.stdin.flush()
    except BrokenPipeError:
        pass                                         # the child ended early: its stderr says why
    finally:
        status = child.wait()
        for reader in readers:
            reader.join()
    if status == 0 and files:
        return [Path(f) for f in files]
    _raise_child_failure([line.decode("utf-8", "replace").strip() for line in errors], status)


def _raise_child_failure(text: list[str], status: int):
    """Raise what the Blender child's stderr lines ``text`` (and its exit ``status``) say went wrong:
    :class:`Cancelled`, the OSError it marked (``ERROR_MARK OS_ERROR errno words``, its words possibly
    none), the error it marked, or a RuntimeError with its last line."""
    from .volume import Cancelled

    if any(line == f"{ERROR_MARK} cancelled" for line in text):
        raise Cancelled()
    marked = [line[len(ERROR_MARK) + 1:] for line in text if line.startswith(ERROR_MARK + " ")]
    if marked and (marked[-1] + " ").startswith(OS_ERROR + " "):
        _, code, words = (marked[-1].split(" ", 2) + ["", ""])[:3]       # an OSError with no words: ("", "")
        raise OSError(int(code) if code.lstrip("-").isdigit() else None, words or "no reason given")
    last = next((line for line in reversed(text) if line), f"exit status {status}")
    raise RuntimeError(marked[-1] if marked else f"Blender's export stopped: {last}")


def _child() -> None:
    """The child of :func:`write_blend_apart`: read the pickled arguments, write the .blend, say
    ``fogdesign-files [JSON list of the paths]`` on stdout and exit 0; or say ``fogdesign-error LINE`` on
    stderr and exit 1."""
    import json
    import pickle
    import threading

    from .volume import Cancelled

    def read(n: int) -> bytes:               # file descriptor 0 itself: a thread blocked in sys.stdin's
        data = b""                           # buffered reader aborts the interpreter as it exits
        while len(data) < n:
            chunk = os.read(0, n - len(data))
            if not chunk:
                raise EOFError("the parent process closed the pipe before the arguments were complete")
            data += chunk
        return data

    design, scene, out, camera, resolution, t, design_file = pickle.loads(read(int.from_bytes(read(8), "little")))
    stop = threading.Event()

    def wait_for_cancel():                   # the cancel line, or the parent gone (its end of the pipe closed)
        os.read(0, len(CANCEL_LINE))
        stop.set()
    threading.Thread(target=wait_for_cancel, daemon=True).start()

    def progress(done, total):
        print(PROGRESS_MARK, done, total, flush=True)
    try:
        files = write_blend(design, scene, out, camera=camera, resolution=resolution, t=t, progress=progress,
                            cancel=stop.is_set, design_file=design_file)
    except Cancelled:
        print(ERROR_MARK, "cancelled", file=sys.stderr, flush=True)
        sys.exit(1)
    except OSError as error:                 # the parent raises it again, for its caller to name the place
        print(ERROR_MARK, OS_ERROR, error.errno, " ".join((error.strerror or str(error)).split()), file=sys.stderr,
              flush=True)
        sys.exit(1)
    except Exception as error:               # a refusal, the missing bpy, a write error: one line
        print(ERROR_MARK, " ".join(str(error).split()), file=sys.stderr, flush=True)
        sys.exit(1)
    print(FILES_MARK, json.dumps([str(f) for f in files]), flush=True)


# --- command line ---------------------------------------------------------------
def add_arguments(p) -> None:
    add_scene_bake_arguments(p, "FILE.blend", "the .blend to write (density.vdb and volume.json go beside it)")


def run(args) -> int:
    return guarded(_run, args)


def _blend_out(text: str) -> Path:
    """The .blend ``--out`` names (:class:`GridError`, exit 2, when it cannot be one)."""
    from .grid import GridError

    out = Path(text)
    if out.suffix.lower() != ".blend":
        raise GridError(f"--out {text!r}: give a file name ending in .blend")
    if not out.parent.is_dir():
        raise GridError(f"--out {text!r}: folder {str(out.parent)!r} does not exist; create it first")
    return out


def _run(args) -> int:
    out, t, resolution, design, scene = scene_bake_inputs(args, _blend_out)   # bad files first: bpy prints notices
    if import_bpy() is None:
        return fail(INSTALL_HINT)
    files = bake_with_progress(args.design, lambda progress: write_blend(
        design, scene, out, camera=args.camera, resolution=resolution, t=t, progress=progress,
        design_file=args.design))
    print(f"{out}: Blender scene with {len(scene.meshes)} meshes and the fog from {files[1].name}"
          f" ({cells_text(resolution)}){scene_box_clause(design, [t], scene)}; {frame_clause(scene.bounds, scene.up)}render it in Blender (Cycles)")
    return 0
