"""Values the format allows at their edges (the smallest positive float, 1e-300, 1e-150, the upper bounds):
the model stays finite and accurate and no RuntimeWarning escapes (warnings are errors in this module).

Truth is independent of the closed forms: composite Simpson quadrature of the term's density along the
segment where float64 can resolve the term, else the limit the format's closed form states (a gaussian
much narrower than the segment holds w sigma sqrt(2 pi) exp(-h^2 / (2 sigma^2)))."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from fogcore.terms import Cosine, Gaussian, Line, Point, Sphere

pytestmark = pytest.mark.filterwarnings("error")

TINY = (5e-324, 1e-300, 1e-150)


def simpson(term, O, P, n=200_001, near=None, scale=None):
    """Composite Simpson of ``term.density`` along O -> P by arc length (n odd nodes). With ``near`` (a
    point) and ``scale`` (a length), in s = s0 + scale sinh(t), s0 the arc length closest to ``near``: the
    nodes crowd there, so a peak ``scale`` wide is resolved on a segment a million times longer."""
    O, P = np.asarray(O, float), np.asarray(P, float)
    L = float(np.linalg.norm(P - O))
    u = (P - O) / L
    if near is None:
        s, ds = np.linspace(0.0, L, n), np.full(n, L / (n - 1))
    else:
        s0 = float((np.asarray(near, float) - O) @ u)
        t = np.linspace(np.arcsinh(-s0 / scale), np.arcsinh((L - s0) / scale), n)
        s, ds = s0 + scale * np.sinh(t), scale * np.cosh(t) * (t[1] - t[0])
    weights = np.ones(n)
    weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
    return float((weights * ds) @ term.density(O + s[:, None] * u) / 3.0)


def tau(term, O, P):
    return float(term.optical_depth(np.array([O], float), np.array([P], float))[0])


@pytest.mark.parametrize("sigma", TINY)
def test_a_narrow_gaussian_holds_its_limit(sigma):
    """Through (or h sigmas beside) a blob far narrower than the segment: w sigma sqrt(2 pi) exp(-h^2/2)."""
    term = Gaussian(weight=0.4, center=(0.0, 0.0, 0.0), sigma=sigma)
    for h in (0.0, 1.5):
        y = h * sigma
        got = tau(term, (-1.0, y, 0.0), (2.0, y, 0.0))
        want = 0.4 * sigma * math.sqrt(2.0 * math.pi) * math.exp(-h * h / 2.0)
        assert math.isfinite(got) and abs(got - want) <= 1e-12 * want + 1e-322
    # a segment that misses it by a metre, one that stops short of it, one that lies in it
    assert tau(term, (-1.0, 1.0, 0.0), (1.0, 1.0, 0.0)) == 0.0
    assert tau(term, (-3.0, 0.0, 0.0), (-1.0, 0.0, 0.0)) == 0.0
    assert tau(term, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)) == 0.0
    rho = term.density(np.array([[0.0, 0.0, 0.0], [sigma, 0.0, 0.0], [1.0, 0.0, 0.0], [1e9, 1e9, 1e9]]))
    assert rho[0] == 0.4 and rho[2] == 0.0 and rho[3] == 0.0
    if sigma >= 1e-300:                                    # sigma itself is a normal float
        assert rho[1] == pytest.approx(0.4 * math.exp(-0.5), rel=1e-14)


@pytest.mark.parametrize("sigma", [1e-3, 1.0, 1e9])
def test_a_gaussian_matches_quadrature(sigma):
    term = Gaussian(weight=1e9, center=(0.1, 0.2, -0.3), sigma=sigma)
    for O, P in (((-5 * sigma, 0.3 * sigma, 0.0), (4 * sigma, -0.2 * sigma, 0.1 * sigma)),
                 ((0.0, 0.0, 0.0), (0.5 * sigma, 0.5 * sigma, 0.0))):
        want = simpson(term, O, P)
        assert tau(term, O, P) == pytest.approx(want, rel=1e-10)


# --- potentials: the density at the centre is w / c, capped where float64 cannot hold it ------------------

@pytest.mark.parametrize("c", TINY)
@pytest.mark.parametrize("kind", ["point", "line", "segment", "sphere"])
def test_a_potential_with_a_tiny_c_is_finite(kind, c):
    """Density finite (w / c, or the cap where that overflows); tau through the centre finite and equal to
    the closed form's limit pi w / sqrt(c d) for an (effectively) infinite segment (sphere: plus the core)."""
    from fogcore.integrals.potentials import DENSITY_CAP
    w, d, radius = 0.4, 1.0, 0.5
    term = {"point": Point(weight=w, center=(0.0, 0.0, 0.0), c=c, d=d),
            "line": Line(weight=w, point=(0.0, 0.0, 0.0), direction=(0.0, 0.0, 1.0), c=c, d=d),
            "segment": Line(weight=w, point=(0.0, 0.0, -1.0), direction=(0.0, 0.0, 1.0), length=2.0, c=c, d=d),
            "sphere": Sphere(weight=w, center=(0.0, 0.0, 0.0), radius=radius, c=c, d=d)}[kind]
    rho = term.density(np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]))
    assert rho[0] == pytest.approx(min(w / c, DENSITY_CAP), rel=1e-15)
    assert rho[1] == pytest.approx(w / (c + d * (9.0 - (radius ** 2 if kind == "sphere" else 0.0))), rel=1e-15)
    got = tau(term, (-1e6, 0.0, 0.0), (1e6, 0.0, 0.0))
    if kind == "sphere":
        want = 2 * radius * w / max(c, w / DENSITY_CAP)    # the core dominates: l_in w / c, capped as rho
    else:
        want = math.pi * w / math.sqrt(c * d) if c * d > 0 else math.pi * w / (math.sqrt(c) * math.sqrt(d))
    assert math.isfinite(got) and got == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("kind", ["point", "sphere"])
def test_potentials_at_their_bounds_match_quadrature(kind):
    """c at 1e9 and d at 5e-324, 1e-150, 1e18 (d = 0 too): tau equals Simpson of the density."""
    for c, d in ((1e9, 1e18), (1.0, 5e-324), (1.0, 1e-150), (1e-3, 0.0), (1.0, 1e18)):
        term = (Point(weight=1e9, center=(0.3, 0.0, 0.0), c=c, d=d) if kind == "point" else
                Sphere(weight=1e9, center=(0.3, 0.0, 0.0), radius=0.2, c=c, d=d))
        O, P = (-1.0, 2e-9, 0.0), (1.5, -1e-9, 0.0)
        width = min(math.sqrt(c / d) if d > 0 else 1.0, 0.01)   # d = 1e18: a peak 1e-9 wide
        if kind == "point":
            want = simpson(term, O, P, near=term.center, scale=width)
        else:                       # split where the ray crosses the core (x = 0.1, 0.5): the density's kinks
            a, b = (0.1, 0.68e-9, 0.0), (0.5, 0.2e-9, 0.0)
            want = (simpson(term, O, a, near=a, scale=width) + simpson(term, a, b)
                    + simpson(term, b, P, near=b, scale=width))
        assert tau(term, O, P) == pytest.approx(want, rel=1e-9), (c, d)


# --- the bake box (fogcore.export.extent): finite, or one line naming the term --------------------------

def _design(*terms):
    from fogcore.design import FogDesign
    return FogDesign(terms=tuple(terms))


@pytest.mark.parametrize("sigma", TINY)
def test_a_blob_too_narrow_for_float64_has_no_box(sigma):
    from fogcore.export.extent import UnboundedError, design_extent
    with pytest.raises(UnboundedError, match=r"^term 0 \(gaussian\) is too small to hold a grid"):
        design_extent(_design(Gaussian(weight=0.4, center=(0.0, 5.0, 0.0), sigma=sigma)), [0.0])


def test_the_box_of_tiny_and_huge_values():
    """A weight of 5e-324 has the box of any weight (the threshold is relative); a d of 5e-324 reaches
    beyond MAX_LENGTH (one line); weights x control values that underflow have no fog (one line)."""
    from fogcore.export.extent import UnboundedError, design_extent
    from fogcore.terms import Polynomial
    box = design_extent(_design(Gaussian(weight=5e-324, center=(1.0, 5.0, 0.0), sigma=3.0)), [0.0])
    np.testing.assert_allclose(box, [[1 - 3 * math.sqrt(2 * math.log(100)), 5 - 3 * math.sqrt(2 * math.log(100)),
                                      -3 * math.sqrt(2 * math.log(100))],
                                     [1 + 3 * math.sqrt(2 * math.log(100)), 5 + 3 * math.sqrt(2 * math.log(100)),
                                      3 * math.sqrt(2 * math.log(100))]], rtol=1e-12)
    box = design_extent(_design(Point(weight=5e-324, center=(0.0, 0.0, 0.0), c=1.0, d=1.0)), [0.0])
    np.testing.assert_allclose(box[1], [math.sqrt(99)] * 3, rtol=1e-12)
    with pytest.raises(UnboundedError, match=r"^term 0 \(point\) reaches 4.48e\+162 from its centre, beyond 1e\+12: it fills all space"):
        design_extent(_design(Point(weight=0.4, center=(0.0, 0.0, 0.0), c=1.0, d=5e-324)), [0.0])
    with pytest.raises(UnboundedError, match="density of 0 everywhere"):
        design_extent(_design(Polynomial(weight=5e-324, axes=((1.0, 0.0, 0.0),), half_width=(1.0,), offset=(0.0,),
                                         control=(5e-324, 0.0), tiling="none")), [0.0])
    box = design_extent(_design(Point(weight=0.4, center=(0.0, 0.0, 0.0), c=5e-324, d=1.0)), [0.0])
    assert np.all(np.isfinite(box)) and np.all(box[1] > box[0])      # centred on 0, float64 resolves it


# --- cosine: wavelengths down to 5e-324 ----------------------------------------------------------------

@pytest.mark.parametrize("wavelength", TINY)
def test_layers_finer_than_float64_average_out(wavelength):
    """|tau| <= w wavelength / (pi |b|) (the sinc bound) along the layers' direction; across them (b = 0)
    the density is constant and tau is L times it; the density stays in [-w, w]."""
    term = Cosine(weight=0.4, direction=(1.0, 0.0, 0.0), wavelength=wavelength, phase=0.3)
    x = np.array([[0.0, 0.0, 0.0], [1.7, 2.0, 0.0], [1e9, 0.0, 0.0]])
    rho = term.density(x)
    assert np.all(np.abs(rho) <= 0.4)
    assert rho[0] == pytest.approx(0.4 * math.cos(0.3), rel=1e-15)
    assert abs(tau(term, (0.0, 0.0, 0.0), (3.0, 0.0, 0.0))) <= 0.4 * wavelength / math.pi + 0.4 * 3.0 * 1e-290   # + the cap on the sinc
    across = tau(term, (1.7, 0.0, 0.0), (1.7, 5.0, -2.0))
    assert across == pytest.approx(math.sqrt(29.0) * float(term.density(np.array([[1.7, 0.0, 0.0]]))[0]), rel=1e-14)


@pytest.mark.parametrize("wavelength", [1e-3, 1.0, 1e9])
def test_a_cosine_matches_quadrature(wavelength):
    term = Cosine(weight=1e9, direction=(0.6, 0.8, 0.0), wavelength=wavelength, phase=-1.0)
    O, P = (0.1, 0.2, 0.3), (0.1 + 2.5 * wavelength, 0.2 - 0.7 * wavelength, 0.3)
    assert tau(term, O, P) == pytest.approx(simpson(term, O, P), rel=1e-9, abs=1e-6)


# --- the command line: exit 0 and nothing on stderr, or one clear line -----------------------------------

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]
SCENE = ROOT / "scenes" / "countryside.json"
EDGE_TERMS = {
    "gaussian-5e-324": {"type": "gaussian", "weight": 0.4, "center": [0, 5, 0], "sigma": 5e-324},
    "gaussian-1e-300": {"type": "gaussian", "weight": 0.4, "center": [0, 5, 0], "sigma": 1e-300},
    "gaussian-weight-5e-324": {"type": "gaussian", "weight": 5e-324, "center": [0, 5, 0], "sigma": 3.0},
    "point-c-5e-324": {"type": "point", "weight": 0.4, "center": [0, 5, 0], "c": 5e-324, "d": 1.0},
    "point-d-5e-324": {"type": "point", "weight": 0.4, "center": [0, 5, 0], "c": 1.0, "d": 5e-324},
    "point-weight-5e-324": {"type": "point", "weight": 5e-324, "center": [0, 5, 0], "c": 1.0, "d": 1.0},
    "sphere-c-1e-300": {"type": "sphere", "weight": 0.4, "center": [0, 5, 0], "radius": 1.0, "c": 1e-300, "d": 1.0},
    "cosine-5e-324": {"type": "cosine", "weight": 0.4, "direction": [1, 0, 0], "wavelength": 5e-324},
    "height-falloff-5e-324": {"type": "height", "weight": 0.4, "base": 0.0, "falloff": 5e-324},
}


def fogdesign(tmp_path, name, *args):
    import json
    import subprocess
    import sys
    design = tmp_path / f"{name}.json"
    design.write_text(json.dumps({"format": "fogdesign", "version": 1, "name": name, "terms": [EDGE_TERMS[name]]}))
    result = subprocess.run([sys.executable, "-m", "fogcore.cli", *[str(a).replace("DESIGN", str(design)) for a in args]],
                            capture_output=True, text=True, timeout=120, cwd=tmp_path)
    return result.returncode, result.stderr.splitlines()


@pytest.mark.parametrize("name", sorted(EDGE_TERMS))
def test_validate_says_nothing_of_an_edge_value(tmp_path, name):
    assert fogdesign(tmp_path, name, "validate", "DESIGN") == (0, [])


@pytest.mark.parametrize("name, code, words", [
    ("gaussian-5e-324", 1, "the fit would scale lengths by inf, as the design's fog is 9.88e-324 across"),
    ("gaussian-1e-300", 1, "as the design's fog is 2.35e-300 across and the scene"),
    ("point-d-5e-324", 1, "as the design's fog is 9e+161 across"),
    ("height-falloff-5e-324", 0, None),
    ("gaussian-weight-5e-324", 0, None),
])
def test_fit_of_an_edge_value(tmp_path, name, code, words):
    got, lines = fogdesign(tmp_path, name, "fit", "DESIGN", "--scene", SCENE, "--out", tmp_path / "fitted.json")
    assert got == code, lines
    if words is None:
        assert lines == []
    else:
        line, = lines
        assert line.startswith(f"fogdesign: {tmp_path / name}.json fitted to {SCENE}: ") and words in line, line


@pytest.mark.parametrize("name, code, words", [
    ("gaussian-1e-300", 1, "term 0 (gaussian) is too small to hold a grid: its fog lies within 3.03e-300 of"),
    ("gaussian-5e-324", 1, "term 0 (gaussian) is too small to hold a grid"),
    ("point-d-5e-324", 1, "term 0 (point) reaches 4.48e+162 from its centre, beyond 1e+12: it fills all space"),
    ("gaussian-weight-5e-324", 0, None),
    ("point-weight-5e-324", 0, None),
])
def test_export_volume_of_an_edge_value(tmp_path, name, code, words):
    got, lines = fogdesign(tmp_path, name, "export", "volume", "DESIGN", "--resolution", "8", "--format", "npy",
                           "--out", tmp_path / "vol")
    assert got == code, lines
    if words is None:
        assert lines == []
    else:
        line, = lines
        assert line.startswith(f"fogdesign: {tmp_path / name}.json: {words}"), line
        assert line.endswith("so the design has no box of its own to bake; give --bounds x0,y0,z0,x1,y1,z1 "
                             "or --scene SCENE"), line


def test_a_bake_stores_a_peak_past_float32_as_its_largest_value(tmp_path):
    """sphere c = 1e-300: its core is 4e299 per unit; the grid holds float32's largest, no cast warning."""
    got, lines = fogdesign(tmp_path, "sphere-c-1e-300", "export", "volume", "DESIGN", "--resolution", "8",
                           "--format", "npy", "--out", tmp_path / "vol")
    assert (got, lines) == (0, [])
    grid = np.load(tmp_path / "vol" / "density.npy")
    assert np.all(np.isfinite(grid)) and grid.max() == np.finfo(np.float32).max
