"""Design > Fit to Scene: fit the open design to the open scene from the design's own extent.

The fit is :func:`fogcore.fit.fit_design`: it reads where the design's fog is, not which scene it
was made for, so it needs no memory of earlier fits and a design that already fits the scene
(fitted before, saved and reopened, made by ``fogdesign new --scene``) is left alone: the status
bar says so and no undo step is pushed. Any other fit is one undo step.
"""
from __future__ import annotations

from fogcore.errors import DesignError
from fogcore.fit import SceneFrame, apply_fit, design_fit, short_view_note


def fit_to_open_scene(document, view) -> str:
    """Fit ``document``'s design to ``view``'s scene (one undo step, or none when it already fits);
    returns what was done, for the status bar."""
    scene = view.scene
    if scene is None:
        return "Open a scene first: Fit to scene maps the design onto it"
    fit = design_fit(document.design, scene.bounds)
    if fit is None:
        return _with_view_note("The design already fits the scene", document.design, scene.bounds)
    try:
        fitted = apply_fit(document.design, fit)
    except DesignError as error:   # a scene so large (1e12 units) the fog leaves the format's bounds
        return f"Cannot fit the design: {error}"
    document.apply(fitted, "Fit to scene")
    return _with_view_note(f"Fitted the design to the scene, {SceneFrame.of(scene.bounds).width:.4g} wide "
                           f"(lengths x{fit.horizontal:.4g})", fitted, scene.bounds)


def _with_view_note(message: str, design, bounds) -> str:
    """``message``, then :func:`fogcore.fit.short_view_note`'s line where the design's view is short."""
    note = short_view_note(design, bounds)
    return message if note is None else f"{message}; {note}"
