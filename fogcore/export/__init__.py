"""Export a fog design as shader code for other renderers (``fogdesign export FORMAT DESIGN``).

One language-neutral description of the exported functions (:mod:`.library`, a tree of
:mod:`.dialect` built on the renderer's own closed forms) and one emitter per language
(:mod:`.emit_glsl`, :mod:`.emit_hlsl`, :mod:`.emit_wgsl`, :mod:`.emit_godot`); :mod:`.formats`
says which files each format writes.
"""
