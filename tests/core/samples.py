"""Designs shared by the core tests."""

FULL = {
    "format": "fogdesign", "version": 1, "name": "everything",
    "fog_color": [0.8, 0.82, 0.85], "max_distance": 400.0, "sky_distance": 350.0,
    "start_distance": 2.0, "max_opacity": 0.95,
    "inscattering": {"color": [1.0, 0.9, 0.7], "strength": 0.6, "exponent": 12.0},
    "wind": {"velocity": [1.0, 0.0, 0.5], "keys": [{"t": 0, "velocity": [1, 0, 0]}, {"t": 4, "velocity": [0, 0, 2]}]},
    "animation": {"duration": 8.0, "loop": True, "tracks": [
        {"target": "/terms/0/weight", "interpolation": "smooth", "keys": [{"t": 0, "value": 0.01}, {"t": 4, "value": 0.02}]},
        {"target": "/terms/3/control", "interpolation": "linear",
         "keys": [{"t": 0, "value": [0.8, 0.1, 0.8]}, {"t": 8, "value": [0.2, 1.0, 0.2]}]},
        {"target": "/fog_color", "interpolation": "step", "keys": [{"t": 0, "value": [0.8, 0.8, 0.8]}]},
    ]},
    "terms": [
        {"type": "constant", "weight": 0.01},
        {"type": "cosine", "weight": 0.003, "direction": [1, 0, 1], "wavelength": 60.0, "phase": 0.5, "name": "wave"},
        {"type": "cosine", "weight": 0.002, "direction": [0, 1, 0], "wavelength": 20.0, "enabled": False},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0]], "half_width": 40.0, "control": [0.8, 0.1, 0.8]},
        {"type": "polynomial", "weight": 0.01, "axes": [[1, 0, 0], [0, 0, 1]], "half_width": [30.0, 20.0],
         "offset": [1.0, -2.0], "control": [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]], "tiling": "none"},
        {"type": "point", "weight": 0.05, "center": [10, 2, -5], "c": 1.0, "d": 0.05, "wind": 0.0},
        {"type": "line", "weight": 0.02, "point": [0, 0, 0], "direction": [0, 1, 0], "c": 1.0, "d": 0.1},
        {"type": "line", "weight": 0.02, "point": [5, 0, 0], "direction": [1, 0, 0], "length": 10.0, "c": 1.0, "d": 0.1},
        {"type": "sphere", "weight": -0.01, "center": [0, 5, 0], "radius": 3.0, "c": 2.0, "d": 0.5},
        {"type": "height", "weight": 0.02, "base": 0.0, "falloff": 0.15, "wind": 0.5},
        {"type": "gaussian", "weight": 0.04, "center": [3, 1, 2], "sigma": 4.0},
    ],
}


def paths(node, prefix=()):
    """Every place in a JSON document, as a tuple of keys and indices (the root first, as ())."""
    yield prefix
    if isinstance(node, dict):
        for key, value in node.items():
            yield from paths(value, prefix + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from paths(value, prefix + (i,))
