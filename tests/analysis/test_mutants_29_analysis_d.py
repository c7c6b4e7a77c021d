"""Issue 29: surviving mutants of ``_roots_on`` and ``stability_margins`` (foanalysis/analysis/margins.py).

Oracles: closed-form roots (x = log w), the documented superlinear convergence of the Illinois
bracketing (a few evaluations per bracket, never the 100 of plain regula falsi), and the documented
JSON reason of an unstable closed loop.
"""
import math

import numpy as np
import pytest

from foanalysis.analysis.margins import _roots_on, stability_margins

CASES = [
    # fun(x), grid w, closed-form roots in x = log w
    (lambda x: x ** 3 - 0.3, np.exp(np.linspace(-3, 3, 7)), [0.3 ** (1 / 3)]),
    (lambda x: np.exp(8 * x) - 2.0, np.exp(np.linspace(-2, 2, 5)), [math.log(2) / 8]),
    # concave increasing / convex decreasing: plain regula falsi keeps the same end for ever
    (lambda x: 2.0 - np.exp(-8 * x), np.exp(np.linspace(-2, 2, 5)), [-math.log(2) / 8]),
    (lambda x: np.exp(-8 * x) - 2.0, np.exp(np.linspace(-2, 2, 5)), [-math.log(2) / 8]),
    (lambda x: np.tanh(20 * (x - 0.1)), np.exp(np.linspace(-2, 2, 3)), [0.1]),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_roots_on_closed_form_and_superlinear(case):
    # mutants 115 (fa never updated: np.where(None, fc, fa)) and 142 (side = +1 always: the
    # Illinois halving of a stale left end never happens)
    f, w, ref = CASES[case]
    calls = [0]

    def fun(x):
        calls[0] += 1
        return f(x)

    roots = _roots_on(fun, w, f(np.log(w)))
    assert roots.size == len(ref)
    np.testing.assert_allclose(np.log(roots), ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(roots, np.exp(ref), rtol=1e-12)
    # Illinois converges superlinearly: from a grid bracket to a few ulps in well under 30 steps
    assert calls[0] <= 30


def test_margins_concave_gain_crossing_closed_form():
    # L = k e^{-tau s}/(s + 1): |L| = 1 at w = sqrt(k^2 - 1); phase crossovers atan(w) + tau w = (2j+1) pi
    from scipy.optimize import brentq

    k, tau = 2.0, 1.0
    m = stability_margins(f"{k}*exp(-{tau}s)/(s+1)")
    np.testing.assert_allclose(m.gain_crossovers, [math.sqrt(k * k - 1)], rtol=1e-12)
    wp = np.asarray(m.phase_crossovers, float)
    ref = [brentq(lambda w: math.atan(w) + tau * w - (2 * j + 1) * math.pi, 1e-9, 1e4, xtol=1e-300,
                  rtol=4 * np.finfo(float).eps) for j in range(min(len(wp), 20))]
    np.testing.assert_allclose(wp[:len(ref)], ref, rtol=1e-12)


def test_unstable_closed_loop_peak_sensitivity_reason():
    # mutant 302: the documented JSON reason of the infinite sensitivity peaks
    # L = 2/(s - 3): closed loop 2/(s - 1), unstable
    m = stability_margins("2/(s - 3)")
    assert m.stable is False
    assert math.isinf(m.peak_sensitivity)
    assert m.reasons["peak_sensitivity"] == "the closed loop is unstable: the sensitivity peaks are infinite"
