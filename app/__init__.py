"""fogdesign's editor: a PySide6 application over the fogcore model.

Layering: :mod:`fogcore` (numpy, no Qt) <- :mod:`fogcore.render` (moderngl) <- ``app``.
The :class:`app.document.Document` holds the current design (its undo stack, path and
selection); every widget changes it only through undo commands and redraws for the fields
it shows (``fields_changed``). How it is looked at (render settings, camera, time, scene) is
the :class:`app.view_state.ViewState`.
"""
