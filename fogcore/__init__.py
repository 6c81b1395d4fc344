"""fogcore: the fog model of Biri, Michelin and Arques (2002), in closed form.

Pure numpy: terms (:mod:`fogcore.terms`), their exact line integrals
(:mod:`fogcore.integrals`), the design and its blend (:mod:`fogcore.design`),
wind and animation, the design file (:mod:`fogcore.io`), refitting a design to
another scene (:func:`fit_design` from the design's own extent, :func:`fit_to_scene` between
two given scene boxes) and ready-made fogs (:mod:`fogcore.presets`). The moderngl
renderer (:mod:`fogcore.render`) sits on top and is imported only on demand.
"""
from importlib import metadata as _metadata

from .design import FogDesign, Inscattering
from .errors import DesignError
from .io import dumps, from_dict, load, loads, save, to_dict
from .fit import fit_design, fit_to_scene
from .terms import TERM_TYPES, Constant, Cosine, Gaussian, Height, Line, Point, Polynomial, Sphere, Term
from .validation import Warning as DesignWarning, validate
from .wind import Wind, WindKey

try:
    __version__ = _metadata.version("fogdesign")
except _metadata.PackageNotFoundError:  # run from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "FogDesign", "Inscattering", "DesignError", "DesignWarning", "dumps", "from_dict", "load", "loads",
    "save", "to_dict", "fit_design", "fit_to_scene", "validate", "TERM_TYPES", "Term", "Constant", "Cosine", "Polynomial", "Point",
    "Line", "Sphere", "Height", "Gaussian", "Wind", "WindKey",
]
