"""Every term family at the bounds of its fields, run inside the runtimes the exports target: the GLSL
export on the GL driver, the WGSL export on wgpu (lavapipe), the HLSL export through glslang to SPIR-V
on wgpu. tau and f against the float64 numpy model on random segments: f within 2e-3, tau within 2e-3
relative (absolute below 1e-3), never NaN.

``tests/core/test_field_bounds.py`` checks that a value at each bound packs finite uniforms and exports;
this runs them. It found the potentials' float32 overflow: a sphere with d = 1e18 and a far centre gave
tau = NaN (r^2 = d (c + d e) overflowed), and a sphere with c / d below about 1e-18 gave f = 0 through a
clear ray (the product of the two exterior pieces' log arguments overflowed). The potentials now pack
w, c and d divided by max(c, d), and the sphere takes one log per piece.
"""
from __future__ import annotations

import copy
from functools import lru_cache

import moderngl
import numpy as np
import pytest

import harness
from designs import segments
from bounds_checks import TERM_FIELDS, TERM_IDS, term_document
from fogcore import io
from fogcore.export import shader_source

TAU_REL = 2e-3
F_ABS = 2e-3
#: beyond this tau, f = 0 in float32 and tau need only stay beyond it (height fog caps its exponent at 80)
OPAQUE = 1e4
#: The exports evaluate the wind's D(t) in the shader, in float32: a cosine's phase is lost once the wind
#: factor times the displacement reaches some 1e4 wavelengths (here 1e9 x 30 m against 25 m). The renderer
#: packs its uniforms in float64 and is not concerned. These keep the checks of NaN and range only.
PHASE_LOST = {"cosine.wind=high"}


def _field_cases():
    """A one-term design per family and numeric field, the field at its high and (closed) low bound."""
    for (kind, f), name in zip(TERM_FIELDS, TERM_IDS):
        yield f"{name}=high", term_document(kind, f, f.high)
        if not f.low_open:
            yield f"{name}={f.low:g}", term_document(kind, f, f.low)


def _potential(kind: str, c: float, d: float, far: bool) -> dict:
    place = [1e9, 1e9, 1e9] if far else [3.0, 2.0, 1.0]
    term = {"type": "line" if kind == "segment" else kind, "weight": 1.0, "c": c, "d": d}
    term["point" if term["type"] == "line" else "center"] = place
    if kind == "sphere":
        term["radius"] = 1e9 if far else 10.0
    if term["type"] == "line":
        term["direction"] = [0.3, 1.0, 0.0]
        if kind == "segment":
            term["length"] = 20.0
    return {"format": "fogdesign", "version": 1, "name": "at bounds", "terms": [term]}


def _potential_cases():
    """Point, line, segment and sphere over the range of c and d, near and at the far bound of position."""
    for kind in ("point", "line", "segment", "sphere"):
        for c in (1e-9, 1.0, 1e9):
            for d in (0.0, 1.0, 1e9, 1e18):
                for far in (False, True):
                    yield f"{kind}-c{c:g}-d{d:g}{'-far' if far else ''}", _potential(kind, c, d, far)


CASES = dict([*_field_cases(), *_potential_cases()])
EYES, ENDS, TIMES = segments(96, 5)


@lru_cache(maxsize=None)
def _reference(name: str):
    """(design, tau, f) of case ``name`` by numpy; a potential's weight set so that tau reaches about 1 on
    these segments (so that f tests the shape, not 0 or 1 everywhere)."""
    doc = copy.deepcopy(CASES[name])
    design = io.from_dict(doc)
    tau, f = np.empty(len(EYES)), np.empty(len(EYES))

    def run():
        for t in np.unique(TIMES):
            at = TIMES == t
            tau[at] = design.optical_depth(EYES[at], ENDS[at], t)
            f[at] = design.transmittance(EYES[at], ENDS[at], t)

    with np.errstate(over="ignore"):     # height fog far below its base: tau = inf (f = 0), as in float32
        run()
        if doc.get("name") == "at bounds" and np.isfinite(tau).all() and tau.max() > 0:
            doc["terms"][0]["weight"] = float(np.clip(2.0 / tau.max(), 1e-300, 1e9))
            design = io.from_dict(doc)
            run()
    return design, tau, f


def _check(name: str, result: np.ndarray, tau: np.ndarray, f: np.ndarray) -> None:
    assert not np.isnan(result[:, :2]).any(), "NaN"
    assert ((result[:, 1] >= 0.0) & (result[:, 1] <= 1.0)).all(), "f outside [0, 1]"
    if name in PHASE_LOST:
        return
    assert np.abs(result[:, 1] - f).max() <= F_ABS, f"f error {np.abs(result[:, 1] - f).max():.2e}"
    clear = tau < OPAQUE
    err = np.abs(result[clear, 0] - tau[clear]) / np.maximum(np.abs(tau[clear]), 1e-3)
    assert err.max(initial=0.0) <= TAU_REL, f"tau relative error {err.max():.2e} at tau {tau[clear][err.argmax()]:.3e}"
    assert (result[~clear, 0] >= OPAQUE).all(), "tau not opaque where numpy's is"


@pytest.fixture(scope="module")
def gl():
    context = moderngl.create_standalone_context(backend="egl")
    yield context
    context.release()


@pytest.mark.parametrize("name", list(CASES))
def test_glsl_export_at_the_bounds_on_the_gl_driver(gl, name):
    design, tau, f = _reference(name)
    with gl:                                  # current again after wgpu ran in this process
        _check(name, harness.run_glsl(gl, shader_source.emit(design, "glsl"), EYES, ENDS, TIMES), tau, f)


@pytest.mark.parametrize("name", list(CASES))
def test_wgsl_export_at_the_bounds_on_wgpu(name):
    design, tau, f = _reference(name)
    _check(name, harness.run_wgsl(shader_source.emit(design, "wgsl"), EYES, ENDS, TIMES), tau, f)


@pytest.mark.parametrize("name", list(CASES))
def test_hlsl_export_at_the_bounds_through_spirv_on_wgpu(name):
    design, tau, f = _reference(name)
    _check(name, harness.run_spirv(harness.hlsl_to_spirv(shader_source.emit(design, "hlsl")), EYES, ENDS, TIMES), tau, f)
