"""foanalysis.paper.measures against closed forms and independent code paths."""
import math

import mpmath
import numpy as np
import pytest

from foanalysis.paper import sampled_data as stability
from foanalysis.paper import measures as M


def test_phase_margin_at_alpha_2_is_the_closed_form():
    m, b, k = 1.0, 44.0, 8000.0
    # |-m w^2 + j b w| = k  ->  m^2 w^4 + b^2 w^2 - k^2 = 0;  PM = atan(b / (m w_c))
    wc = math.sqrt((-b**2 + math.sqrt(b**4 + 4 * m**2 * k**2)) / (2 * m**2))
    got = M.contact_phase_margin([2.0], m, b, k)[2.0]
    assert got["crossover_rad_s"] == pytest.approx(wc, rel=1e-6)
    assert got["phase_margin_deg"] == pytest.approx(math.degrees(math.atan(b / (m * wc))), abs=1e-4)


def test_phase_margin_at_alpha_1_is_the_first_order_loop():
    # alpha = 1: Z = (m + b) j w, L = k / ((m + b) j w): crossover k/(m+b), phase margin exactly 90 deg
    got = M.contact_phase_margin([1.0], 1.0, 44.0, 8000.0)[1.0]
    assert got["crossover_rad_s"] == pytest.approx(8000.0 / 45.0, rel=1e-6)
    assert got["phase_margin_deg"] == pytest.approx(90.0, abs=1e-6)


def test_ordering_ranges_on_crossing_lines():
    w = np.logspace(-1, 2, 301)
    # curves w^(a-1) for a = 0.5, 1.5: ordered by alpha (increasing) only above w = 1
    curves = [w ** (a - 1.0) for a in (0.5, 1.5)]
    r = M.ordering_ranges(w, [0.5, 1.5], curves)
    assert r["increasing_from_rad_s"] == pytest.approx(w[np.argmax(w > 1.0)])
    assert r["decreasing_up_to_rad_s"] == pytest.approx(w[w < 1.0][-1])
    assert M.ordering_ranges(w, [1.5, 0.5], curves[::-1])["increasing_from_rad_s"] == r["increasing_from_rad_s"]


@pytest.mark.parametrize("alpha", [1.3, 1.9])
def test_phase_approach_matches_the_exact_phase(alpha):
    r = M.phase_approach(alpha, 1e4)
    z = 1e4**alpha * complex(math.cos(alpha * math.pi / 2), math.sin(alpha * math.pi / 2)) + 44j * 1e4
    assert r["phase_at_top_deg"] == pytest.approx(-math.degrees(math.atan2(z.imag, z.real)), abs=1e-9)
    w = r["reached_at_rad_s"]
    zw = w**alpha * complex(math.cos(alpha * math.pi / 2), math.sin(alpha * math.pi / 2)) + 44j * w
    assert abs(-math.degrees(math.atan2(zw.imag, zw.real)) + 90 * alpha) == pytest.approx(5.0, abs=1e-6)


def test_w_plane_explanation_agrees_with_the_backward_euler_loop():
    derived = 44 * 0.004 / (0.7 + 44 * 0.004)  # corrected eq. 20
    be = stability.critical_sigma(0.3, 0.004, 1.0, 44.0, 8000.0, method="backward_euler")
    mid = 0.5 * (derived + float(be))
    r = M.w_plane_explanation(mid)
    # the roots are those of the corrected eq. 17
    g = 0.21 * 8000.0
    for w in r["roots"]:
        assert abs(0.7 * 0.004 * w**3 + 44 * 0.004 * w**2 + g * 0.004 * (1 - mid) * w + g * mid) < 1e-6 * g
    assert not r["routh_stable"] and r["backward_euler_stable"]
    # independent code path: the spectral radius of the backward-Euler loop at that sigma is below 1
    assert float(stability.spectral_radius(mid, 0.3, 0.004, 1.0, 44.0, 8000.0, method="backward_euler")) < 1.0
    below = M.w_plane_explanation(0.9 * derived)
    assert below["routh_stable"] and below["backward_euler_stable"]


def test_laurent_series_of_S_against_mpmath():
    r = M.laurent_S()
    assert r["exact"][:2] == ["1", "-1/2"] and r["paper"] == ["1", "-1"]
    with mpmath.workdps(60):
        x = mpmath.mpf("1e-8")
        c0 = 1 / mpmath.expm1(x) - 1 / x  # constant term, + x/12 + ...
        assert float(c0) == pytest.approx(-0.5, abs=1e-8)
        assert float((c0 + mpmath.mpf(1) / 2) / x) == pytest.approx(1 / 12, rel=1e-6)


def test_exact_bound_under_the_eq7_gain_is_the_eq11_bound_times_beta_one_minus_beta():
    r = M.exact_bound_by_law()
    crit = float(stability.critical_sigma(0.3, 0.004, 1.0, 44.0, 8000.0))
    assert r["eq11"] == pytest.approx(crit)
    # eq. 7's gain sigma/b_d on rho is eq. 11 with sigma / (beta(1-beta)): stable just below, unstable just above
    for f, stable in ((0.999, True), (1.001, False)):
        rho = float(stability.spectral_radius(f * r["eq7_gain"] / 0.21, 0.3, 0.004, 1.0, 44.0, 8000.0))
        assert (rho < 1.0) is stable


@pytest.mark.parametrize("alpha", [0.7, 1.1, 1.3, 1.9, 2.0])
def test_eq8_is_an_identity_to_round_off(alpha):
    w = np.logspace(-3, 5, 200)
    assert M.eq8_identity_error(w, alpha=alpha, rho=0.7) < 1e-13
    # the measure is not blind: the paper's reading with the real and imaginary parts swapped is far off
    z = 1.0 * (1j * w) ** alpha + 44.0 * (1j * w + 0.7)
    swapped = (1j * w**alpha * math.cos(alpha * math.pi / 2) + 44.0 * (1j * w + 0.7)
               + w**alpha * math.sin(alpha * math.pi / 2))
    assert np.max(np.abs(swapped - z) / np.abs(z)) > 1e-3
