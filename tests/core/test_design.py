"""The design's transmittance and blend, exactly as the format defines them."""
import numpy as np
import pytest

import fogcore
from fogcore import Constant, FogDesign, Gaussian, Inscattering

EYE = np.zeros((1, 3))


def const(k, **kw):
    return FogDesign(terms=(Constant(weight=k),), **kw)


def test_constant_fog_is_beer_lambert():
    ends = np.array([[10.0, 0, 0], [0, 0, 50.0], [3.0, 4.0, 0.0]])
    np.testing.assert_allclose(const(0.02).transmittance(EYE, ends), np.exp(-0.02 * np.array([10, 50, 5])))


def test_start_distance_begins_the_integral_along_the_ray():
    design = const(0.1, start_distance=4.0)
    f = design.transmittance(EYE, [[10.0, 0, 0], [3.0, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(f, [np.exp(-0.6), 1.0, 1.0])


def test_points_beyond_max_distance_are_fully_fogged():
    f = const(0.0, max_distance=100.0).transmittance(EYE, [[99.0, 0, 0], [101.0, 0, 0]])
    np.testing.assert_array_equal(f, [1.0, 0.0])


def test_max_opacity_keeps_far_things_faintly_visible():
    f = const(1.0, max_opacity=0.9, max_distance=50.0).transmittance(EYE, [[30.0, 0, 0], [60.0, 0, 0]])
    np.testing.assert_allclose(f, [0.1, 0.1])


def test_negative_density_is_clamped_to_no_fog():
    assert const(-0.5).transmittance(EYE, [[10.0, 0, 0]])[0] == 1.0


def test_disabled_terms_do_not_count():
    design = FogDesign(terms=(Constant(weight=0.1), Constant(weight=5.0, enabled=False)))
    assert design.optical_depth(EYE, [[2.0, 0, 0]])[0] == pytest.approx(0.2)
    assert design.density([[1.0, 2.0, 3.0]])[0] == pytest.approx(0.1)


def test_wind_slides_each_term_by_its_factor():
    blob = Gaussian(weight=1.0, center=(0.0, 0.0, 0.0), sigma=1.0)
    design = FogDesign(terms=(blob,), wind=fogcore.Wind(velocity=(1.0, 0.0, 0.0)))
    assert design.density([[3.0, 0, 0]], t=3.0)[0] == pytest.approx(1.0)
    still = FogDesign(terms=(Gaussian(weight=1.0, center=(0.0, 0.0, 0.0), sigma=1.0, wind=0.0),), wind=design.wind)
    assert still.density([[0.0, 0, 0]], t=3.0)[0] == pytest.approx(1.0)
    # The integral moves with the density: the segment shifted by D(t) sees the same fog.
    a = design.optical_depth([[-5.0, 0.5, 0]], [[5.0, 0.5, 0]], t=0.0)
    b = design.optical_depth([[-2.0, 0.5, 0]], [[8.0, 0.5, 0]], t=3.0)
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_blend_and_inscattering_glow_towards_the_sun():
    design = const(0.1, fog_color=(0.5, 0.5, 0.5),
                   inscattering=Inscattering(color=(1.0, 0.5, 0.0), strength=0.4, exponent=2.0))
    sun = np.array([0.0, 0.0, 2.0])  # need not be unit
    u = np.array([[0.0, 0.0, 1.0], [0.0, 0.6, 0.8], [0.0, 0.0, -1.0]])
    glow = 0.4 * np.array([1.0, 0.64, 0.0])
    expected_fog = np.array([0.5, 0.5, 0.5]) + glow[:, None] * np.array([1.0, 0.5, 0.0])
    np.testing.assert_allclose(design.fog_color_along(u, sun), expected_fog)
    c_in = np.array([[0.1, 0.2, 0.3]] * 3)
    f = np.array([0.25, 0.5, 1.0])
    np.testing.assert_allclose(design.blend(c_in, f, u, sun), f[:, None] * c_in + (1 - f[:, None]) * expected_fog)


def test_zero_length_segments_and_broadcast_eye():
    design = const(0.3)
    f = design.transmittance(np.array([1.0, 2.0, 3.0]), [[1.0, 2.0, 3.0], [1.0, 2.0, 13.0]])
    np.testing.assert_allclose(f, [1.0, np.exp(-3.0)])


def test_height_fog_far_below_its_base_saturates_without_overflow(recwarn):
    import warnings

    from fogcore import Height
    warnings.simplefilter("error")
    for weight in (0.02, 0.0):
        design = FogDesign(terms=(Height(weight=weight, base=0.0, falloff=2.5),))
        k = design.density([[0.0, -1000.0, 0.0]])
        tau = design.optical_depth([[0.0, -1000.0, 0.0]], [[0.0, -900.0, 10.0]])
        assert np.all(np.isfinite(k)) and np.all(np.isfinite(tau))
        assert (k[0] > 1e300) == (weight > 0) and (tau[0] > 1e300) == (weight > 0)


def test_validate_warns_of_a_polynomial_too_costly_to_render():
    from fogcore import Polynomial
    from fogcore.validation import POLYNOMIAL_COST_WARNING, polynomial_cost

    def poly(degree):
        n = degree + 1
        control = tuple(tuple(tuple(1.0 for _ in range(n)) for _ in range(n)) for _ in range(n))
        return Polynomial(weight=0.01, axes=((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)), half_width=(10.0,) * 3,
                          offset=(0.0,) * 3, control=control)

    assert polynomial_cost(poly(16)) == 17 ** 3 * 25 > POLYNOMIAL_COST_WARNING
    assert polynomial_cost(poly(3)) == 4 ** 3 * 5 < POLYNOMIAL_COST_WARNING
    slow = [str(w) for w in fogcore.validate(FogDesign(terms=(poly(16),)))]
    assert any("/terms/0/control" in w and "slow" in w for w in slow)
    assert not any("slow" in str(w) for w in fogcore.validate(FogDesign(terms=(poly(3),))))


def test_transmittance_uses_the_fog_settings_as_animated_at_t():
    design = fogcore.from_dict({
        "format": "fogdesign", "version": 1, "sky_distance": 50.0,
        "animation": {"duration": 10, "tracks": [
            {"target": "/start_distance", "keys": [{"t": 0, "value": 0.0}, {"t": 10, "value": 8.0}]},
            {"target": "/max_opacity", "keys": [{"t": 0, "value": 1.0}, {"t": 10, "value": 0.5}]},
            {"target": "/sky_distance", "keys": [{"t": 0, "value": 50.0}, {"t": 10, "value": 10.0}]}]},
        "terms": [{"type": "constant", "weight": 0.1}]})
    end = [[10.0, 0.0, 0.0]]
    assert design.transmittance(EYE, end, t=0.0)[0] == pytest.approx(np.exp(-1.0))
    # t = 5: start 4 m, so tau = 0.6; max opacity 0.75 keeps f >= 0.25
    assert design.transmittance(EYE, end, t=5.0)[0] == pytest.approx(np.exp(-0.6))
    assert design.transmittance(EYE, [[40.0, 0, 0]], t=5.0)[0] == pytest.approx(0.25)
    from fogcore.reference import sky_transmittance
    # the sky at t = 10 lies 10 m out, the integral starts at 8 m: tau = 0.2, f floor 0.5
    assert sky_transmittance(design, [0.0, 0.0, 0.0], [[1.0, 0, 0]], t=10.0)[0] == pytest.approx(np.exp(-0.2))
