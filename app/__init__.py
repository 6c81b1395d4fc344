"""fogdesign's editor: a PySide6 application over the fogcore model.

Layering: :mod:`fogcore` (numpy, no Qt) <- :mod:`fogcore.render` (moderngl) <- ``app``.
The :class:`app.document.Document` holds the current design; every widget changes it
only through undo commands and redraws on its ``changed`` signal.
"""
