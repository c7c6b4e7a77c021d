"""Riemann-Liouville initial conditions (``ic_form="rl"``) against Mittag-Leffler closed forms in mpmath."""
import mpmath as mp
import numpy as np
import pytest

import foanalysis
from foanalysis.errors import ParameterError


def ml(z, a, b, terms=400, dps=50):
    """E_{a,b}(z) by a fixed-length series at high precision (|z| <= ~3 here)."""
    with mp.workdps(dps):
        z, a, b = mp.mpf(z), mp.mpf(a), mp.mpf(b)
        return float(mp.fsum(z**k / mp.gamma(a * k + b) for k in range(terms)))


T = np.array([0.05, 0.3, 1.0, 2.0])


def test_half_order_rl_value_of_the_integral():
    # D^0.5 y + y = 0 with [D^-0.5 y](0+) = c: Y = c/(s^0.5 + 1), y = c t^-0.5 E_{0.5,0.5}(-t^0.5)
    c = 2.5
    r = foanalysis.fotf("1/(s^0.5+1)").forced_response(np.concatenate(([0.0], T)), np.zeros(T.size + 1),
                                                       method="exact", ic=[c], ic_form="rl")
    ref = [c * t**-0.5 * ml(-t**0.5, "0.5", "0.5") for t in T]
    assert np.allclose(r.y[1:], ref, rtol=1e-11, atol=0)


def test_order_1_5_two_rl_values_with_a_step():
    # D^1.5 y + y = 1, [D^0.5 y](0+) = p, [D^-0.5 y](0+) = q:
    # Y = 1/(s (s^1.5+1)) + (p + q s)/(s^1.5+1)
    p, q = 0.7, -1.2
    r = foanalysis.fotf("1/(s^1.5+1)").step_response(T, method="exact", ic=[p, q], ic_form="rl")
    ref = [t**1.5 * ml(-t**1.5, "1.5", "2.5") + p * t**0.5 * ml(-t**1.5, "1.5", "1.5")
           + q * t**-0.5 * ml(-t**1.5, "1.5", "0.5") for t in T]
    assert np.allclose(r.y, ref, rtol=1e-11, atol=1e-13)


def test_rl_and_caputo_agree_for_integer_orders():
    # y'' + y = 0: RL and Caputo initial values are the same numbers (y'(0), y(0) in RL's order)
    t = np.linspace(0, 5, 51)
    g = foanalysis.fotf("1/(s^2+1)")
    rl = g.forced_response(t, np.zeros(t.size), method="exact", ic=[0.5, 2.0], ic_form="rl")  # y'(0), y(0)
    cap = g.forced_response(t, np.zeros(t.size), method="exact", ic=[2.0, 0.5])             # y(0), y'(0)
    assert np.max(np.abs(rl.y - cap.y)) < 1e-12
    assert np.max(np.abs(cap.y - (2.0 * np.cos(t) + 0.5 * np.sin(t)))) < 1e-12


def test_bad_ic_form():
    with pytest.raises(ParameterError, match="ic_form must be"):
        foanalysis.fotf("1/(s+1)").step_response(T, method="exact", ic=[1.0], ic_form="grunwald")
