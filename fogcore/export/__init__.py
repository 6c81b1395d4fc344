"""Exports of a design for other tools: baked volumes and ready-to-render scenes.

No Qt here. Each format lives in its own module and is listed once in
:data:`fogcore.export.formats.FORMATS` (name -> module, function, help line),
which is what ``fogdesign export FORMAT`` dispatches on.
"""
