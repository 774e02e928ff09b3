"""The independent references of pysph_adaptive.references satisfy the
laws they are built from."""
import numpy as np
import pytest

from pysph_adaptive.references import (CYLINDER_SERIES, added_mass,
                                       band_error, cylinder_entry,
                                       greenhow_lin_penetration, segment_area,
                                       stoker_wet_bed, wetted_halfwidth)

G = 9.81


def test_stoker_bore_satisfies_jump_and_rarefaction():
    h_up, h_down = 0.15, 0.018
    hm, um, s = stoker_wet_bed(h_up, h_down, G)
    assert h_down < hm < h_up
    # mass across the bore: S (hm - h_down) = hm um
    assert abs(s * (hm - h_down) - hm * um) < 1e-12 * s * hm
    # momentum across the bore, in the bore's frame
    lhs = hm * (um - s)**2 + 0.5 * G * hm**2
    rhs = h_down * s**2 + 0.5 * G * h_down**2
    assert abs(lhs - rhs) < 1e-10 * rhs
    # Riemann invariant through the rarefaction
    assert abs(um + 2 * np.sqrt(G * hm) - 2 * np.sqrt(G * h_up)) < 1e-12
    # the scene's case: 1.186 m/s, bore 63.4 mm high
    assert abs(s - 1.1857) < 1e-3 and abs(hm - 0.0634) < 1e-3


def test_stoker_refuses_a_deeper_downstream():
    with pytest.raises(ValueError, match='h_down'):
        stoker_wet_bed(0.1, 0.2)


def test_segment_area_limits():
    r = 0.05
    assert segment_area(r, 0.0) == 0.0
    assert abs(segment_area(r, r) - 0.5 * np.pi * r**2) < 1e-15
    assert abs(segment_area(r, 2 * r) - np.pi * r**2) < 1e-15


def test_cylinder_momentum_without_gravity():
    """With g = 0 the body and its added mass keep their momentum: at half
    immersion (von Karman: m_a = pi rho R^2 / 2) V = m U0 / (m + m_a)."""
    r, rho_b, u0 = 0.055, 500.0, 2.955
    m = rho_b * np.pi * r**2
    t = np.linspace(0.0, 0.05, 501)
    d, v = cylinder_entry(t, r, rho_b, 1000.0, u0, g=0.0)
    k = np.argmin(abs(d - r))
    ma = added_mass(r, d[k], 1000.0)
    assert abs((m + ma) * v[k] - m * u0) < 1e-6 * m * u0
    assert abs(ma - 0.5 * np.pi * 1000.0 * r**2) < 1e-3 * ma


def test_wagner_wets_faster_than_geometry():
    t = np.linspace(1e-6, 1e-4, 20)
    geo = wetted_halfwidth(t, 0.5e-3, 5.0, 'geometric')
    wag = wetted_halfwidth(t, 0.5e-3, 5.0, 'wagner')
    assert np.all(wag > geo)
    assert abs(wag[-1] - 2 * np.sqrt(0.5e-3 * 5.0 * 1e-4)) < 1e-15


def test_band_error():
    assert band_error(1.0, 0.5, 2.0) == 0.0
    assert abs(band_error(3.0, 0.5, 2.0) - 0.5) < 1e-15
    assert abs(band_error(0.0, 0.5, 2.0) - 0.25) < 1e-15


@pytest.mark.parametrize('series', sorted(CYLINDER_SERIES))
def test_cylinder_penetration_data_in_si_units(series):
    """The digitised series come back in s and m from first contact: they
    start at the surface, deepen, never faster than the 2.955 m/s of
    entry (the water only slows the body at first), and end in the first
    0.16 s at a depth of 1.2-1.5 D, as plotted."""
    t, d = greenhow_lin_penetration(series)
    assert np.all(np.diff(t) > 0) and np.all(np.diff(d) > 0)
    assert abs(t[0]) < 1e-3 and abs(d[0]) < 1e-3
    assert np.all(np.diff(d) / np.diff(t) < 2.955)
    assert 0.11 < t[-1] < 0.16 and 1.2 * 0.11 < d[-1] < 1.5 * 0.11


def test_cylinder_penetration_refuses_an_unknown_series():
    with pytest.raises(ValueError, match='series'):
        greenhow_lin_penetration('cip')
