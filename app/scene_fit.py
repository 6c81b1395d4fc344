"""Design > Fit to scene: refit the open design from the scene it was made for to the open scene.

:class:`DesignFrames` remembers which scene bounds the current design is made for: a design that is
opened, recovered or new (the undo stack is empty) is taken to be in the bundled designs' metres
(:data:`fogcore.presets.REFERENCE_BOUNDS`, the 200 m countryside); a preset instantiated for a scene
and a fitted design are made for that scene. Opening another scene changes nothing, so the next fit
maps the design from the old scene to the new one. The fit is one undo step; undo and redo bring
back the frame of the design they restore (designs are frozen: the very objects are recognised).
"""
from __future__ import annotations

import numpy as np

import fogcore
from fogcore.fit import SceneFrame
from fogcore.presets import REFERENCE_BOUNDS


class DesignFrames:
    def __init__(self, document, view):
        self.document = document
        self.view = view
        self.bounds = np.asarray(REFERENCE_BOUNDS, dtype=np.float64)
        self._known: dict[int, tuple[object, np.ndarray]] = {}
        document.changed.connect(self._on_design_change)

    def made_for(self, design, bounds) -> None:
        """Record that ``design`` is fitted to a scene of ``bounds``."""
        self._known[id(design)] = (design, np.asarray(bounds, dtype=np.float64))
        if design is self.document.design:
            self.bounds = self._known[id(design)][1]

    def _on_design_change(self, design) -> None:
        known = self._known.get(id(design))
        if known is not None and known[0] is design:
            self.bounds = known[1]
        elif self.document.undo_stack.count() == 0:  # opened, new or recovered: the bundled designs' metres
            self.bounds = np.asarray(REFERENCE_BOUNDS, dtype=np.float64)

    def fit(self) -> str:
        """Fit the design to the open scene (one undo step); returns what was done, for the status bar."""
        scene = self.view.scene
        if scene is None:
            return "Open a scene first: Fit to scene maps the design onto it"
        before = self.document.design
        try:
            after = fogcore.fit_to_scene(before, self.bounds, scene.bounds)
        except fogcore.DesignError as error:   # a scene so large (1e12 units) the fog leaves the format's bounds
            return f"Cannot fit the design: {error}"
        old, new = SceneFrame.of(self.bounds).width, SceneFrame.of(scene.bounds).width
        self.made_for(before, self.bounds)
        self._known[id(after)] = (after, np.asarray(scene.bounds, dtype=np.float64))
        self.document.apply(after, "Fit to scene")
        self.bounds = self._known[id(after)][1]
        if after == before:
            return "The design already fits the scene"
        return (f"Fitted the design from a scene {old:.4g} wide to this one, {new:.4g} wide "
                f"(lengths x{new / old:.4g})")
