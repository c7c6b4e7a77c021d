"""Issue 29: the JSON documents and repr of the margins and norms, Nyquist counts of biproper loops,
system_bode of a delayed system, the Routh evaluator with special functions.

Oracles: python-control (``stability_margins``, ``norm``, ``bandwidth``, ``nyquist_response``'s count,
closed-loop poles) on integer-order loops; closed forms (gm = 60/K of K/((s+1)(s+2)(s+3)) at
w = sqrt(11), the phase of exp(-0.3 s) 2/(1.5 s^0.8 + 1), the roots of FO characteristic equations
on the principal sheet); the documented keys of ``margins --json`` (the MarginsResult docstring).
"""
import json
import math
import warnings

import control
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq
from scipy.special import gamma as gamma_fn

from foanalysis.analysis.bode import system_bode
from foanalysis.analysis.margins import stability_margins
from foanalysis.analysis.norms import system_norms
from foanalysis.analysis.nyquist import nyquist_response
from foanalysis.analysis.routh import routh_table

# the keys of `foanalysis margins --json` (MarginsResult's attributes, gain_margin_db, stable_means, units)
MARGINS_KEYS = {"system", "stable", "stable_means", "gain_margin", "gain_margin_db", "phase_margin_deg",
                "gain_crossover", "phase_crossover", "delay_margin", "peak_sensitivity",
                "peak_sensitivity_frequency", "peak_complementary_sensitivity", "bandwidth", "hinf_norm", "h2_norm",
                "gain_crossovers", "phase_crossovers", "gain_margins", "phase_margins_deg", "delay_margins",
                "omega_range", "units", "reasons"}
NORM_KEYS = {"hinf_norm", "peak_frequency", "h2_norm", "hinf_reason", "h2_reason"}


def _close(a, b, rtol=1e-6):
    return a == pytest.approx(b, rel=rtol)


# ---------------------------------------------------------------------- margins --json against python-control
def test_margins_json_of_a_stable_loop_matches_python_control():
    K = 12.0
    L = control.tf([K], np.polymul(np.polymul([1, 1], [1, 2]), [1, 3]))
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(L)
    T = control.feedback(L, 1)
    assert np.all(np.real(T.poles()) < 0)
    d = json.loads(json.dumps(stability_margins("12/((s+1)*(s+2)*(s+3))").as_dict()))
    assert set(d) == MARGINS_KEYS
    assert d["stable"] is True
    # closed form: phase -180 deg at w^2 = 11, |L| = K/60 there
    assert _close(d["gain_margin"], 60 / K) and _close(gm, 60 / K)
    assert _close(d["phase_crossover"], math.sqrt(11)) and _close(wpc, math.sqrt(11))
    assert _close(d["gain_margin_db"], 20 * math.log10(60 / K))
    assert _close(d["phase_margin_deg"], pm) and _close(d["gain_crossover"], wgc)
    assert _close(d["delay_margin"], math.radians(pm) / wgc)
    assert _close(d["peak_sensitivity"], 1 / sm, 1e-5) and _close(d["peak_sensitivity_frequency"], wms, 1e-3)
    assert _close(d["peak_complementary_sensitivity"], float(control.norm(T, "inf")), 1e-5)
    assert _close(d["bandwidth"], float(control.bandwidth(T)), 1e-5)
    assert _close(d["hinf_norm"], float(control.norm(L, "inf")), 1e-6)  # = |L(0)| = 2
    assert _close(d["h2_norm"], float(control.norm(L, 2)), 1e-8)
    assert d["gain_crossovers"] == [pytest.approx(wgc, rel=1e-6)]
    assert d["phase_crossovers"] == [pytest.approx(math.sqrt(11), rel=1e-6)]
    assert d["gain_margins"] == [pytest.approx(60 / K, rel=1e-6)]
    assert d["phase_margins_deg"] == [pytest.approx(pm, rel=1e-6)]
    assert d["delay_margins"] == [pytest.approx(math.radians(pm) / wgc, rel=1e-6)]
    assert d["reasons"] == {}


def test_margins_json_of_an_unstable_loop_says_stable_false():
    L = control.tf([10.0], [1, 3, 2, 0])
    assert np.any(np.real(control.feedback(L, 1).poles()) > 0)
    m = stability_margins("10/(s*(s+1)*(s+2))")
    d = m.as_dict()
    assert m.stable is False and d["stable"] is False
    assert _close(d["gain_margin"], 0.6) and _close(d["gain_margin_db"], 20 * math.log10(0.6))
    assert d["delay_margin"] is None and d["h2_norm"] is None and d["hinf_norm"] is None


def test_margins_json_of_an_undecided_loop_says_stable_null():
    # s + 1 + s exp(-s): a neutral quasi-polynomial, no verdict
    m = stability_margins("exp(-s)*s/(s+1)")
    d = json.loads(json.dumps(m.as_dict()))
    assert m.stable is None and d["stable"] is None and "undecided" in d["reasons"]["stable"]


# ---------------------------------------------------------------------- repr: counts and the first three crossovers
def _delay_loop_phase_crossovers(hi):
    """Where arg(2 exp(-0.3jw)/(1.5 (jw)^0.8 + 1)) = -(2k+1) pi, below hi: closed-form phase and brentq."""
    def phase(w):
        z = 1.5 * w**0.8 * np.exp(0.4j * np.pi) + 1.0
        return -0.3 * w - np.angle(z)

    out, k = [], 0
    while True:
        target = -(2 * k + 1) * math.pi
        if phase(hi) > target:
            return out
        out.append(brentq(lambda w: phase(w) - target, 1e-3, hi, xtol=1e-14))
        k += 1


@pytest.mark.parametrize("hi, n", [(60.0, 3), (80.0, 4)])
def test_margins_repr_lists_counts_and_at_most_three_crossovers(hi, n):
    ref = _delay_loop_phase_crossovers(hi)
    assert len(ref) == n
    wgc = brentq(lambda w: abs(1.5 * (1j * w) ** 0.8 + 1.0) - 2.0, 0.1, 10.0, xtol=1e-14)  # |L| = 1
    m = stability_margins("2*exp(-0.3s)/(1.5s^0.8 + 1)", omega_range=(0.5, hi))
    text = repr(m)
    head = ", ".join(f"{w:.6g}" for w in ref[:3])
    tail = ", ...]" if n > 3 else "]"
    assert f"phase_crossovers={n} [{head}{tail}" in text
    assert text.endswith(f"gain_crossovers=1 [{wgc:.6g}])")
    assert text.startswith("MarginsResult(system='exp(-0.3s) * (2) / (1.5*s^0.8 + 1)', stable=True, ")


def test_margins_repr_of_a_textbook_loop():
    L = control.tf([1.0], [1, 3, 2, 0])
    gm, pm, _, wpc, wgc, _ = control.stability_margins(L)
    text = repr(stability_margins("1/(s*(s + 1)*(s + 2))"))
    assert f"gain_margin={gm:.6g} at {wpc:.6g} rad/s" in text
    assert f"phase_margin_deg={pm:.6g} at {wgc:.6g} rad/s" in text
    assert f"phase_crossovers=1 [{math.sqrt(2):.6g}]" in text and f"gain_crossovers=1 [{wgc:.6g}]" in text
    # no crossover at all: an empty list, and None where nothing is reached
    text = repr(stability_margins("0.5/(s^0.7+1)"))
    assert "phase_crossovers=0 []" in text and "gain_crossovers=0 []" in text
    assert "gain_margin=inf at None rad/s" in text and "delay_margin=None" in text


# ---------------------------------------------------------------------- norms as_dict
def test_norms_as_dict_keys_and_values_against_python_control():
    G = control.tf([1.0], [1, 3, 2])
    d = system_norms("1/((s+1)*(s+2))").as_dict()
    assert set(d) == NORM_KEYS
    assert _close(d["hinf_norm"], 0.5, 1e-12) and _close(d["hinf_norm"], float(control.norm(G, "inf")), 1e-5)
    # closed form: int_0^inf dw / ((w^2 + 1)(w^2 + 4)) = pi/12
    assert _close(d["h2_norm"], math.sqrt(1 / 12), 1e-10) and _close(d["h2_norm"], float(control.norm(G, 2)), 1e-8)
    assert d["peak_frequency"] == 0.0  # |G| falls monotonically from w = 0
    assert d["hinf_reason"] is None and d["h2_reason"] is None


def test_norms_as_dict_gives_the_reason_of_an_infinite_norm_as_margins_does():
    # biproper: |G| -> 1, H2 infinite (relative degree 0); H-infinity = |G(0)| = 2
    n = system_norms("(s+2)/(s+1)")
    d = n.as_dict()
    assert set(d) == NORM_KEYS
    assert d["h2_norm"] == math.inf and d["hinf_norm"] == pytest.approx(2.0) and d["hinf_reason"] is None
    assert d["h2_reason"] and "relative degree" in d["h2_reason"]
    # the same reason that margins --json gives for the loop's H2 norm
    assert stability_margins("(s+2)/(s+1)").as_dict()["reasons"]["h2_norm"] == d["h2_reason"]
    # unstable: both infinite, both with a reason
    d = system_norms("1/(s-1)").as_dict()
    assert d["hinf_norm"] == math.inf and d["h2_norm"] == math.inf and d["hinf_reason"] and d["h2_reason"]


# ---------------------------------------------------------------------- Nyquist counts of biproper loops
@pytest.mark.parametrize("num, den", [([1, 2], [1, 1]), ([-3, -3], [1, 2]), ([-3, 3], [1, 1]), ([1, 0, 4], [1, 2, 1]),
                                      ([-2, -1], [1, -1]), ([-0.5, -2], [1, 1]), ([1, 1], [1, -2]),
                                      ([-2, -4], [1, 1]), ([3, 1], [2, 1])])
def test_nyquist_count_of_biproper_loops_matches_python_control(num, den):
    L = control.tf(num, den)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        count = control.nyquist_response(L).count
    Z = int(np.sum(np.real(control.feedback(L, 1).poles()) > 0))
    P = int(np.sum(np.real(L.poles()) > 0))
    r = nyquist_response(L)
    assert (r.encirclements, r.open_loop_unstable, r.closed_loop_unstable) == (count, P, Z)
    assert r.integrator_order == 0.0


@pytest.mark.parametrize("loop, z", [
    ("(s^0.5 + 2)/(s^0.5 + 1)", 0),  # 1 + L = (2 s^0.5 + 3)/(.): s^0.5 = -1.5 is off the principal sheet
    ("-3*(s^0.5+1)/(s^0.5+2)", 0),  # (-2 s^0.5 - 1): s^0.5 = -0.5, off the sheet; L(inf) = -3
    ("-2*(s^0.5+0.25)/(s^0.5+1)", 1),  # (0.5 - s^0.5): s = 0.25 in the right half-plane; L(inf) = -2
    ("(s^1.5 - 1)/(s^1.5+2)", 0),  # (2 s^1.5 + 1): s^1.5 = -0.5, arg s = 120 deg
])
def test_nyquist_count_of_fo_biproper_loops_matches_their_roots(loop, z):
    r = nyquist_response(loop)
    assert (r.encirclements, r.open_loop_unstable, r.closed_loop_unstable) == (z, 0, z)


def test_nyquist_biproper_loop_through_minus_one_at_infinity_has_no_count():
    # L(inf) = -1: 1 + L = -1/(s + 1) reaches 0 as w -> inf, the curve ends on -1
    r = nyquist_response("-(s+2)/(s+1)")
    assert r.encirclements is None and r.closed_loop_unstable is None


# ---------------------------------------------------------------------- system_bode of a delayed system
def test_system_bode_approximates_a_delay_by_pade_five():
    W = np.logspace(-1, 1, 9)
    b = system_bode("exp(-0.1s)/(s^0.5+1)", W, approximations=("oustaloup",), band=(1e-3, 1e3), order=5)
    assert b.notes == []
    ap = b.approximations["oustaloup"]
    assert ap["pade_order"] == 5
    exact = np.exp(-0.1j * W) / ((1j * W) ** 0.5 + 1.0)
    np.testing.assert_allclose(b.response, exact, rtol=1e-12)
    # Oustaloup N = 5 over 6 decades and Pade(5) of 0.1 s at w <= 10 rad/s: close to the closed form
    np.testing.assert_allclose(ap["mag_db"], 20 * np.log10(np.abs(exact)), atol=0.1)
    np.testing.assert_allclose(ap["phase_deg"], np.degrees(np.unwrap(np.angle(exact))), atol=1.0)
    # and without a delay no Pade order
    b = system_bode("1/(s^0.5+1)", W, approximations=("oustaloup",))
    assert b.approximations["oustaloup"]["pade_order"] is None


# ---------------------------------------------------------------------- Routh evaluator with special functions
def test_routh_evaluator_with_a_gamma_coefficient():
    # s^2 + 2 s + Gamma(k): Hurwitz iff Gamma(k) > 0 (k > 0, or -2 < k < -1 ...)
    k = sp.Symbol("k")
    r = routh_table([1, 2, sp.gamma(k)])
    f = r.evaluator([k])
    grid = np.array([-1.5, -0.5, 0.5, 2.0, 3.5])
    stable, entries = f(grid)
    np.testing.assert_array_equal(stable, gamma_fn(grid) > 0)
    np.testing.assert_allclose(entries[-1], gamma_fn(grid), rtol=1e-12)
    roots_ok = [np.all(np.roots([1, 2, gamma_fn(x)]).real < 0) for x in grid]
    np.testing.assert_array_equal(stable, roots_ok)
