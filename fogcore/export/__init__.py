"""Exports of a design for other tools: baked volumes, ready-to-render scenes, and shader code.

No Qt here. Each format lives in its own module and is listed once in
:data:`fogcore.export.formats.FORMATS` (name -> module, function, help line),
which is what ``fogdesign export FORMAT`` dispatches on.

The shader exports (glsl, hlsl, wgsl, godot, threejs) share one language-neutral description of
the exported functions (:mod:`.library`, a tree of :mod:`.dialect` built on the renderer's own
closed forms) and one emitter per language (:mod:`.emit_glsl`, :mod:`.emit_hlsl`,
:mod:`.emit_wgsl`, :mod:`.emit_godot`).
"""
