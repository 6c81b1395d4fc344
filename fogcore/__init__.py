"""fogcore: the fog model of Biri, Michelin and Arques (2002), in closed form.

Pure numpy: terms (:mod:`fogcore.terms`), their exact line integrals
(:mod:`fogcore.integrals`), the design and its blend (:mod:`fogcore.design`),
wind and animation, and the design file (:mod:`fogcore.io`). The moderngl
renderer (:mod:`fogcore.render`) sits on top and is imported only on demand.
"""
from .design import FogDesign, Inscattering
from .errors import DesignError
from .io import dumps, from_dict, load, loads, save, to_dict
from .terms import TERM_TYPES, Constant, Cosine, Gaussian, Height, Line, Point, Polynomial, Sphere, Term
from .validation import Warning as DesignWarning, validate
from .wind import Wind, WindKey

__all__ = [
    "FogDesign", "Inscattering", "DesignError", "DesignWarning", "dumps", "from_dict", "load", "loads",
    "save", "to_dict", "validate", "TERM_TYPES", "Term", "Constant", "Cosine", "Polynomial", "Point",
    "Line", "Sphere", "Height", "Gaussian", "Wind", "WindKey",
]
