"""``fogdesign export threejs DESIGN --scene SCENE [--camera NAME] --out DIR``: a page that shows the fog in three.js.

The folder holds ``index.html``, ``main.js`` (a module script), ``scene.glb`` and ``fog.glsl``
(the GLSL export). As the paper does it: the scene is drawn into a render target with a float
depth texture, then a full-screen pass turns each depth into a world point and applies
``fog_apply`` (the sky: the design's sky distance along the ray, or the fog colour at full
opacity). Orbit controls, a time readout and play / pause (an animation that does not loop stops at
its end, as in the editor; a looping one plays on, the wind blowing on); ``?time=T`` holds the time, ``?start=T``
plays from T, ``?step=DT`` advances DT seconds a frame (frame-exact, for tests), ``?probe=f`` writes f per pixel (float32, base64) into ``<pre id="fog-probe">`` for tests.

three.js (:data:`THREE_VERSION`, pinned) comes from the jsDelivr CDN by default; with
``--three DIR`` (a ``node_modules/three`` folder, e.g. the one ``scripts/npm-deps.sh`` installs)
its few files are copied into the folder, and the page needs no internet. A browser refuses
module scripts and ``fetch`` on ``file://``: serve the folder, ``python3 -m http.server -d DIR``,
and open http://127.0.0.1:8000/.

A scene far from the origin (georeferenced, 5e6 units east) is written as three.js users place one: in a local
frame (:func:`~fogcore.export.local_frame.local_origin`, as the Mitsuba and Blender exports). ``scene.glb`` and
``fog.glsl`` hold positions relative to that world point, ``main.js`` puts the glTF scene at it
(``gltf.scene.position``: three.js composes ``modelViewMatrix`` in float64 JavaScript, relative to the eye,
before it uploads it) and gives the fog the eye relative to it, subtracted in float64. With world positions a
float32 vertex or eye there moves in steps of 0.5 units: the 1 m ball came out as blocks, the fog as facets.
The camera and the orbit controls stay in world coordinates. A scene round the origin is written as before. A
design with a track that a local frame cannot carry (:func:`~fogcore.export.local_frame.unmovable_tracks`: a
cosine's wavelength or direction, a polynomial's axes) keeps its fog in world coordinates, and the line says so.
"""
from __future__ import annotations

import json
import os
import shutil
import struct
import tempfile
from html import escape
from pathlib import Path

import numpy as np

from ..errors import UsageError
from ..overwrite import check_replaceable, has_header
from ..scene_flags import add_scene_flags
from .local_frame import (frame_clause, is_world, local_origin, origin_text, origin_words, unmovable_tracks,
                          world_kept_clause)
from .shader_source import emit

THREE_VERSION = "0.187.0"
CDN = f"https://cdn.jsdelivr.net/npm/three@{THREE_VERSION}"

#: The files of the three package the page imports (GLTFLoader's own imports included).
THREE_FILES = ("build/three.module.js", "build/three.core.js", "examples/jsm/controls/OrbitControls.js",
               "examples/jsm/loaders/GLTFLoader.js", "examples/jsm/utils/BufferGeometryUtils.js",
               "examples/jsm/utils/SkeletonUtils.js")

_ASSETS = Path(__file__).with_name("threejs_page")
PAGE_MARK = "<!-- Written by `fogdesign export threejs`."
"""The comment in the page's index.html that tells a re-export the folder is its own."""
PAGE_FILES = ("index.html", "main.js", "scene.glb", "fog.glsl", "three")
"""What a page folder holds (``three`` with ``--three``): all a re-export may replace."""


def add_arguments(p) -> None:
    p.add_argument("design", metavar="DESIGN", help="fog design file (.json)")
    p.add_argument("--out", required=True, metavar="DIR", help="the folder to write (created; an earlier export there is replaced)")
    p.add_argument("--prefix", default="fog_", metavar="NAME", help="the functions' name prefix instead of fog_")
    add_scene_flags(p, required=True)
    p.add_argument("--camera", metavar="NAME", help="the scene camera the page starts from (default: the scene's)")
    p.add_argument("--size", default="960x540", metavar="WxH", help="canvas size in pixels (default 960x540)")
    p.add_argument("--three", metavar="DIR",
                   help="a node_modules/three folder (three " + THREE_VERSION + ") to copy into the page, "
                        "so that it needs no internet (default: load three from the jsDelivr CDN)")


def page_config(design, scene, camera, size, sky_distance, origin=(0.0, 0.0, 0.0), fog_origin=(0.0, 0.0, 0.0)) -> dict:
    """What main.js reads: the camera (world coordinates), the lights, the sky, the fog's sky rule, the time
    range (``duration`` in seconds and ``loop``: where playing stops; duration None: no animation), ``origin``
    and ``fog_origin``, the world points (scene units) that scene.glb's and fog.glsl's positions are relative to."""
    animation = design.animation
    return {
        "size": list(size),
        "origin": list(map(float, origin)),
        "fog_origin": list(map(float, fog_origin)),
        "camera": {"eye": list(map(float, camera.eye)), "target": list(map(float, camera.target)),
                   "up": list(map(float, camera.up)), "fov_y": camera.fov_y, "near": camera.near, "far": camera.far},
        "sun": {"direction": list(map(float, scene.sun.direction)), "color": list(map(float, scene.sun.color)),
                "intensity": scene.sun.intensity},
        "ambient": scene.ambient,
        "sky_color": list(map(float, scene.sky_color)),
        "sky_distance": -1.0 if sky_distance is None else float(sky_distance),
        "min_transmittance": max(0.0, 1.0 - float(design.max_opacity)),
        "duration": None if animation is None else float(animation.duration),
        "loop": animation is not None and animation.loop,
        "design": design.name,
    }


def write_page(design, scene, camera, out: Path, size, design_source: str, prefix: str = "fog_",
               three_dir: Path | None = None) -> list[str]:
    """Write the page folder ``out`` atomically (a temporary folder beside it, then a rename;
    an existing ``out`` is replaced only once the new one is complete, and only when it is empty or holds an
    earlier page and nothing else: else :class:`UsageError`). Returns the file names. A scene far from the
    origin is written in a local frame (module docstring)."""
    out = Path(out)
    if out.is_dir():                # replaced whole: everything in it must be an earlier page's
        earlier = PAGE_FILES if has_header(out / "index.html", PAGE_MARK) else ()
        check_replaceable(out, sorted(p.name for p in out.iterdir()), earlier)
    if three_dir is not None:
        missing = [f for f in THREE_FILES if not (three_dir / f).is_file()]
        if missing:
            raise UsageError(f"--three {str(three_dir)!r}: no {missing[0]} there; give a node_modules/three "
                             f"folder of three {THREE_VERSION} (scripts/npm-deps.sh installs one in .cache/npm)")
    origin = local_origin(scene.bounds)
    fog_origin = np.zeros(3) if unmovable_tracks(design) else origin
    temp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        (temp / "fog.glsl").write_text(emit(design, "glsl", design_source, prefix, origin=fog_origin, up=scene.up),
                                       encoding="utf-8")
        _write_glb(scene, temp / "scene.glb", origin)
        local = three_dir is not None
        if local:
            for name in THREE_FILES:
                (temp / "three" / name).parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(three_dir / name, temp / "three" / name)
        base = "./three" if local else CDN
        imports = {"three": f"{base}/build/three.module.js", "three/addons/": f"{base}/examples/jsm/"}
        config = page_config(design, scene, camera, size, design.sky_distance, origin, fog_origin)
        html = (_ASSETS / "index.html").read_text(encoding="utf-8")
        html = html.replace("{{importmap}}", json.dumps({"imports": imports}, indent=2))
        html = html.replace("{{frame}}", _frame_comment(origin, fog_origin, scene.up))
        html = html.replace("{{title}}", escape(f"fog: {design.name or Path(design_source).stem}"))
        html = html.replace("{{width}}", str(size[0])).replace("{{height}}", str(size[1]))
        (temp / "index.html").write_text(html, encoding="utf-8")
        main = (_ASSETS / "main.js").read_text(encoding="utf-8")
        main = main.replace("{{config}}", json.dumps(config, indent=2)).replace("{{prefix}}", prefix)
        (temp / "main.js").write_text(main, encoding="utf-8")
        os.chmod(temp, 0o755)
        _replace_folder(temp, out)
    except BaseException:
        shutil.rmtree(temp, ignore_errors=True)
        raise
    return sorted(p.name for p in out.iterdir())


def page_frame_clause(design, bounds, up: str = "y") -> str:
    """What the command's line and the editor's status bar say, before the rest, of the frame of a page for
    ``design`` over a scene of box ``bounds`` (its mesh file's up axis ``up``): :func:`~fogcore.export.local_frame.frame_clause`, and for a far
    scene whose design keeps its fog in world coordinates, why."""
    clause = frame_clause(bounds, up)
    return f"{clause}{world_kept_clause(design)}" if clause else ""


def _frame_comment(origin, fog_origin, up: str = "y") -> str:
    """The lines index.html's comment adds for a scene far from the origin (its mesh file's up axis ``up``)."""
    if is_world(origin):
        return ""
    fog = ("fog.glsl's too" if not is_world(fog_origin) else
           "fog.glsl's are world positions (a track of the design's layers cannot be moved)")
    return (f"\n     Far from the origin: scene.glb's {origin_words(origin, up)}; {fog}.\n"
            f"     main.js places the glTF scene at {origin_text(origin)} and passes the fog the eye minus "
            f"{origin_text(fog_origin)}.")


def _write_glb(scene, path: Path, origin) -> None:
    """The scene's mesh as binary glTF, its positions relative to ``origin`` ((3,) scene units, y up). One (y up)
    is copied, far from the origin with its default scene's root nodes put under a node translated by
    ``-origin`` (:func:`_moved_glb`); any other is converted by trimesh (a z-up mesh turned to y up as the scene
    loader turned it, then moved by ``-origin`` in float64, into its vertices or its node matrices)."""
    source = scene.mesh_source
    if source is not None and Path(source).suffix.lower() == ".glb" and scene.up == "y":
        data = Path(source).read_bytes()
        moved = data if is_world(origin) else _moved_glb(data, origin)
        if moved is not None:
            path.write_bytes(moved)
            return
    import trimesh

    from ..scene import Z_UP_TO_Y_UP, trimesh_type

    mesh = trimesh.load(str(source), file_type=trimesh_type(source))
    if scene.up == "z":
        mesh.apply_transform(Z_UP_TO_Y_UP)
    if not is_world(origin):
        mesh.apply_transform(trimesh.transformations.translation_matrix(-np.asarray(origin, np.float64)))
    mesh.export(str(path), file_type="glb")


def _moved_glb(data: bytes, origin) -> bytes | None:
    """The GLB ``data`` with its default scene's root nodes under one new node translated by ``-origin``
    (float64 in its JSON; three.js composes it with theirs in float64) and its binary chunk as it is: materials,
    textures and extensions kept. None for a GLB without a scene (trimesh converts it)."""
    from ..gltf_views import GLB_MAGIC, JSON_CHUNK

    length, _ = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20:20 + length])
    if not doc.get("scenes"):
        return None
    nodes = doc.setdefault("nodes", [])
    default = doc["scenes"][doc.get("scene", 0)]
    nodes.append({"name": "fogdesign local frame", "translation": [-float(v) for v in origin],
                  "children": default.get("nodes", [])})
    default["nodes"] = [len(nodes) - 1]
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    rest = data[20 + length:]
    return (struct.pack("<III", GLB_MAGIC, 2, 20 + len(text) + len(rest)) + struct.pack("<II", len(text), JSON_CHUNK)
            + text + rest)


def _replace_folder(new: Path, out: Path) -> None:
    if not out.exists():
        os.replace(new, out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old.", dir=out.parent))
    os.rmdir(old)
    os.replace(out, old)
    os.replace(new, out)
    shutil.rmtree(old, ignore_errors=True)


def run(args) -> int:
    from ..render.cli import MAX_IMAGE_SIDE, parse_size
    from ..scene_flags import scene_of
    from .cli_common import load_design
    from .shader_cli import check_prefix, guarded

    def body() -> str:
        prefix = check_prefix(args.prefix)
        size = parse_size(args.size, "--size", MAX_IMAGE_SIDE)
        out = Path(args.out)
        if not args.out.strip():        # Path("") is the current folder, which the page would replace whole
            raise UsageError(f"--out {args.out!r}: no folder named; give the folder to write the page into")
        if out.exists() and not out.is_dir():
            raise UsageError(f"--out {args.out!r}: is a file; give a folder (it is created, or an earlier export replaced)")
        if not out.parent.is_dir():
            raise UsageError(f"--out {args.out!r}: the folder {str(out.parent)!r} does not exist; create it first")
        design = load_design(args.design)
        scene = scene_of(args)
        files = write_page(design, scene, scene.camera_flag(args.camera), out, size, args.design, prefix,
                           Path(args.three) if args.three else None)
        return (f"threejs: wrote {out}/ ({', '.join(files)}); {page_frame_clause(design, scene.bounds, scene.up)}"
                f"serve it with: python3 -m http.server -d {out} 8000")

    return guarded(args, body, "folder")
