"""``fogdesign export FORMAT ...``: the table of export formats and the subcommand built from it.

Each row names a module that defines ``add_arguments(parser)`` (its flags;
importing it must stay cheap: heavy libraries are imported inside ``run``)
and ``run(args) -> int`` (exit status: 0 done, 1 a bad file or a failed
export, 2 a bad flag value). Adding a format is one row here and its module.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class ExportFormat:
    name: str
    module: str
    help: str


FORMATS: tuple[ExportFormat, ...] = (
    ExportFormat("volume", "fogcore.export.volume_cli",
                 "bake the density on a grid: density.npy, Mitsuba .vol, OpenVDB .vdb, volume.json"),
    ExportFormat("mitsuba", "fogcore.export.mitsuba",
                 "a Mitsuba 3 scene (scene.xml, meshes, camera, sun and sky, the fog as a medium)"),
    ExportFormat("blender", "fogcore.export.blender",
                 "a Blender .blend (scene, camera, sun, the fog as a Volume from density.vdb, Cycles)"),
    ExportFormat("glsl", "fogcore.export.shader_cli",
                 "GLSL 3.30 / GLSL ES 3.00 functions (three.js, WebGL 2, OpenGL): fog_apply and friends"),
    ExportFormat("hlsl", "fogcore.export.shader_cli",
                 "HLSL functions (Unity custom function node, Unreal custom expression)"),
    ExportFormat("wgsl", "fogcore.export.shader_cli", "WGSL functions (WebGPU, wgpu, Bevy)"),
    ExportFormat("godot", "fogcore.export.shader_cli",
                 "a Godot 4 FogVolume shader (shader_type fog) and a .gdshaderinc of the functions"),
    ExportFormat("threejs", "fogcore.export.threejs",
                 "a three.js page (index.html, main.js, scene.glb, fog.glsl): the fog over the scene, animated"),
)


def register(subparsers) -> None:
    """Add ``export`` with one sub-command per row of :data:`FORMATS` to ``fogdesign``'s parser."""
    parser = subparsers.add_parser(
        "export", help="export a design for other tools (" + ", ".join(f.name for f in FORMATS) + ")",
        description="Export DESIGN for another tool in one of the FORMATs below; "
                    "`fogdesign export FORMAT --help` lists the options of one format.")
    formats = parser.add_subparsers(dest="format", metavar="FORMAT", required=True)
    for fmt in FORMATS:
        module = importlib.import_module(fmt.module)
        p = formats.add_parser(fmt.name, help=fmt.help, description=fmt.help[0].upper() + fmt.help[1:] + ".")
        module.add_arguments(p)
        p.set_defaults(run=module.run)
