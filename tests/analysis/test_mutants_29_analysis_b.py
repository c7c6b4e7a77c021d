"""Issue 29: the JSON documents and repr of the margins and norms, Nyquist counts of biproper loops,
system_bode of a delayed system, the Routh evaluator with special functions.

Oracles: python-control (``stability_margins``, ``norm``, ``bandwidth``, ``nyquist_response``'s count,
closed-loop poles) on integer-order loops; closed forms (gm = 60/K of K/((s+1)(s+2)(s+3)) at
w = sqrt(11), the phase of exp(-0.3 s) 2/(1.5 s^0.8 + 1), the roots of FO characteristic equations
on the principal sheet); the documented keys of ``margins --json`` (the MarginsResult docstring).
"""
import json
import math
import re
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
from foanalysis.systems import fotf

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
    assert d["system"] == str(fotf("12/((s+1)*(s+2)*(s+3))")) == "(12) / (s^3 + 6*s^2 + 11*s + 6)"
    assert d["stable_means"] == "closed loop L/(1+L) under unit negative feedback"  # as `margins --help` says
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
    gm, pm, sm, wpc, wgc, _ = control.stability_margins(L)
    text = repr(stability_margins("1/(s*(s + 1)*(s + 2))"))
    shown = dict(re.findall(r"(delay_margin|peak_sensitivity)=([-+0-9.e]+|None)", text))
    assert float(shown["delay_margin"]) == pytest.approx(math.radians(pm) / wgc, rel=1e-5)
    assert float(shown["peak_sensitivity"]) == pytest.approx(1 / sm, rel=1e-5)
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
                                      ([-2, -4], [1, 1]), ([3, 1], [2, 1]),
                                      ([-2, 1], [4, 1]), ([-8, 1], [2, 1])])  # L(inf) = -1/2, -4: a ratio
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
    ("(1 - 2*s^0.5)/(4*s^0.5 + 1)", 0),  # (2 s^0.5 + 2): s^0.5 = -1, off the sheet; L(inf) = -1/2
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


# ---------------------------------------------------------------------- beyond the sample: margins' other branches
def _mixed_loop():
    """A stable loop with three gain crossovers, one of negative phase margin (python-control: 95, -113, 124 deg)."""
    num = 6 * np.polymul([1, 0.33], [1, 2 * 0.32 * 1.13, 1.13**2])
    den = np.polymul(np.polymul([1, 0], [1, 4.8]), np.polymul([1, 2 * 0.033 * 1.84, 1.84**2], [1, 3 * 1.84]))
    return control.tf(num, den)


def test_margins_of_a_loop_with_mixed_sign_phase_margins_match_python_control():
    L = _mixed_loop()
    assert np.all(np.real(control.feedback(L, 1).poles()) < 0)
    _, pms, _, _, wgcs, _ = control.stability_margins(L, returnall=True)
    pms, wgcs = np.asarray(pms), np.asarray(wgcs)
    assert np.any(pms < 0) and np.any(pms > 0)
    m = stability_margins(L)
    assert m.stable is True
    order = np.argsort(wgcs)
    np.testing.assert_allclose(m.gain_crossovers, wgcs[order], rtol=1e-6)
    np.testing.assert_allclose(m.phase_margins_deg, pms[order], rtol=1e-6, atol=1e-6)
    # reported: the smallest magnitude (95 deg), not the most negative (-113 deg)
    i = int(np.argmin(np.abs(pms)))
    assert m.phase_margin_deg == pytest.approx(pms[i], rel=1e-6) and m.gain_crossover == pytest.approx(wgcs[i], rel=1e-6)
    # delay margins by definition: the extra delay tau with exp(-j w tau) L(j w) = -1, tau > 0
    resp = np.array([complex(L(1j * w)) for w in wgcs[order]])
    tau = np.mod(np.angle(resp) + np.pi, 2 * np.pi) / wgcs[order]
    np.testing.assert_allclose(m.delay_margins, tau, rtol=1e-6)
    assert all(t > 0 for t in m.delay_margins)
    assert m.delay_margin == pytest.approx(tau.min(), rel=1e-6)
    # python-control finds no phase crossover: gain margin infinite (null in JSON, with the reason)
    assert m.gain_margin == math.inf and m.as_dict()["gain_margin"] is None and m.reasons["gain_margin"]


def test_margins_json_keeps_the_range_searched():
    d = stability_margins("1/(s*(s + 1)*(s + 2))", omega_range=(0.5, 60.0)).as_dict()
    assert d["omega_range"] == [0.5, 60.0]


def test_a_zero_of_L_at_the_origin_is_no_phase_crossover():
    # L = 10 s/(s + 1)^4: phase 90 - 4 atan(w) = -180 deg at w = tan(67.5 deg) = 1 + sqrt(2); L(0) = 0
    w = 1 + math.sqrt(2)
    m = stability_margins("10*s/(s+1)^4")
    assert m.phase_crossovers == [pytest.approx(w, rel=1e-9)]
    assert m.gain_margins == [pytest.approx((1 + w**2) ** 2 / (10 * w), rel=1e-9)]
    # (python-control lists w = 0 too, with gm = inf; here a zero of L is never a crossover: the curve leaves
    # the origin at +90 deg, it does not cross the negative real axis there)
    assert m.gain_margin == pytest.approx((1 + w**2) ** 2 / (10 * w), rel=1e-9) and "gain_margin" not in m.reasons


def test_bandwidth_reasons_at_the_edges():
    # T(0) = 0 (a zero of L at the origin): undefined, with that reason
    m = stability_margins("s/(s+1)")
    assert m.bandwidth is None and "|T(0)| = 0" in m.reasons["bandwidth"]
    # a range that starts above the bandwidth (python-control: 0.796 rad/s)
    L = control.tf([1.0], [1, 3, 2, 0])
    assert float(control.bandwidth(control.feedback(L, 1))) < 10
    m = stability_margins("1/(s*(s + 1)*(s + 2))", omega_range=(10.0, 100.0))
    assert m.bandwidth is None and "already 3 dB below" in m.reasons["bandwidth"]


def test_undecided_loop_still_has_sensitivity_peaks_and_bandwidth():
    # s + 2 + 0.5 s exp(-s): neutral, no stability verdict; the peaks and bandwidth are still those of the
    # closed forms S = 1/(1 + L), T = L/(1 + L) on a dense grid (|S| -> 1/(1 - 0.5) = 2 as w -> inf)
    m = stability_margins("(0.5*exp(-s)*s + 1)/(s+1)")
    assert m.stable is None
    w = np.logspace(-4, np.log10(m.omega_range[1]), 200001)
    s = 1j * w
    L = (0.5 * np.exp(-s) * s + 1) / (s + 1)
    S, T = np.abs(1 / (1 + L)), np.abs(L / (1 + L))
    assert m.peak_sensitivity == pytest.approx(S.max(), rel=1e-4)
    assert m.peak_complementary_sensitivity == pytest.approx(T.max(), rel=1e-4)
    assert m.bandwidth == pytest.approx(w[np.argmax(T < 0.5 * 10 ** (-3 / 20))], rel=1e-4)


@pytest.mark.parametrize("rng, msg", [((1.0, 1.0), "lo < hi"), ((1.0, 1e31), "inside"), ((1e-31, 1.0), "inside")])
def test_margins_omega_range_checks(rng, msg):
    from foanalysis.errors import ParameterError

    with pytest.raises(ParameterError, match=msg):
        stability_margins("1/(s+1)", omega_range=rng)


# ---------------------------------------------------------------------- beyond the sample: norms' edges
def test_hinf_of_a_biproper_loop_with_a_negative_high_frequency_gain():
    # |G(jw)|^2 = (1 + 4 w^2)/(1 + w^2) rises from 1 to 4: the supremum 2 is the limit w -> inf
    n = system_norms("(1 - 2*s)/(s+1)")
    assert n.hinf == pytest.approx(2.0, rel=1e-12) and n.peak_frequency == math.inf
    w = np.logspace(-3, 6, 50)
    assert np.all(np.abs((1 - 2j * w) / (1j * w + 1)) < n.hinf)


def test_h2_of_a_half_order_pole_at_the_origin_diverges_for_that_reason():
    # |G|^2 ~ 1/w at 0: int_0 dw/w diverges (q = -1/2 exactly); q = -0.4 converges:
    # (1/pi) int_0^inf w^-0.8/(1 + w^2) dw = 1/(2 sin(0.1 pi))
    n = system_norms("1/(s^0.5*(s+1))")
    assert n.h2 == math.inf and "not integrable" in n.h2_reason and "w^-0.5" in n.h2_reason
    assert system_norms("1/(s^0.4*(s+1))").h2 == pytest.approx(math.sqrt(1 / (2 * math.sin(0.1 * math.pi))), rel=1e-9)


# ---------------------------------------------------------------------- beyond the sample: reasons, Nyquist, Bode, Routh
@pytest.mark.parametrize("g, words", [("1/(s*(s+1))", "imaginary axis"), ("1/(s^2+1)", "imaginary axis"),
                                      ("1/(s^0.5)", "imaginary axis"),
                                      # the pole at s = 0 of a retarded system: s + 1 + exp(-s) has no root on the
                                      # axis (1 + cos w = 0 needs w = pi, where w - sin w = pi != 0) nor right of it
                                      ("1/(s*(s + 1 + exp(-s)))", "imaginary axis"),
                                      ("1/((s-1)*(s-2))", "unstable (2 pole(s) with Re s > 0)"),
                                      ("1/(s-1)", "unstable (1 pole(s) with Re s > 0)")])
def test_norm_reasons_tell_a_pole_on_the_axis_from_poles_on_the_right(g, words):
    n = system_norms(g)
    assert n.hinf == math.inf and words in n.hinf_reason


def test_nyquist_of_a_loop_with_a_zero_at_the_origin():
    # L = s/(s + 1)^2: no integrator (order 0, not -1); 1 + L = (s^2 + 3 s + 1)/(s + 1)^2 is stable
    L = control.tf([1, 0], [1, 2, 1])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        count = control.nyquist_response(L).count
    r = nyquist_response("s/(s+1)^2")
    assert r.integrator_order == 0.0
    assert (r.encirclements, r.closed_loop_unstable) == (count, 0) == (0, 0)


def test_nyquist_of_a_delayed_top_term_has_no_count():
    # L(jw) -> 1/(1 + 0.5 exp(-jw)) as w -> inf: no limit, so no count
    assert nyquist_response("(s+2)/(s + 1 + 0.5*s*exp(-s))").encirclements is None


def test_system_bode_entries_states_units_and_notes():
    W = np.logspace(-1, 1, 5)
    b = system_bode("exp(-0.1s)/(s^0.5+1)", W, approximations=("oustaloup",), order=5)
    assert b.approximations["oustaloup"]["states"] == (2 * 5 + 1) + 5  # Oustaloup's 2N + 1 poles, Pade(5)
    b = system_bode("1/(s+1)", W, approximations=("oustaloup",))
    ap = b.approximations["oustaloup"]
    assert ap["states"] == 1 and ap["max_mag_err_db"] < 1e-9  # nothing fractional: exact
    assert b.as_dict()["units"] == {"omega": "rad/s", "mag": "dB", "phase": "deg (continuous)"}
    # improper: no realisation, the method is left out with the reason
    b = system_bode("s^1.5+1", W, approximations=("oustaloup", "refined_oustaloup"))
    assert b.approximations == {}
    assert len(b.notes) == 2 and b.notes[0].startswith("oustaloup left out: ") and "improper" in b.notes[0]
    assert b.notes[1].startswith("refined_oustaloup left out: ")


def test_routh_evaluator_zero_entry_is_not_stable():
    # s^2 + k s + 1: Hurwitz iff k > 0; at k = 0 the roots +-j lie on the axis
    k = sp.Symbol("k")
    stable, _ = routh_table([1, k, 1]).evaluator([k])(np.array([-1.0, 0.0, 1e-9, 1.0]))
    expected = [bool(np.all(np.roots([1, x, 1]).real < 0)) for x in (-1.0, 0.0, 1e-9, 1.0)]
    assert stable.tolist() == expected == [False, False, True, True]


# ---------------------------------------------------------------------- the bode / nyquist --json documents
def test_nyquist_json_document_against_the_closed_form_and_python_control():
    # L = 10/(s (s + 1)(s + 2)): unstable closed loop, two clockwise turns (python-control), no open-loop RHP pole
    w = np.logspace(-2, 2, 40)
    d = json.loads(json.dumps(nyquist_response("10/(s*(s+1)*(s+2))", omega=w).as_dict()))
    assert set(d) == {"system", "omega", "re", "im", "encirclements_clockwise", "integrator_order",
                      "open_loop_unstable_poles", "closed_loop_unstable_poles"}
    ref = 10 / (1j * w * (1j * w + 1) * (1j * w + 2))
    np.testing.assert_allclose(d["omega"], w, rtol=0)
    np.testing.assert_allclose(np.array(d["re"]) + 1j * np.array(d["im"]), ref, rtol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        count = control.nyquist_response(control.tf([10.0], [1, 3, 2, 0])).count
    assert (d["encirclements_clockwise"], d["integrator_order"]) == (count, 1.0) == (2, 1.0)
    assert (d["open_loop_unstable_poles"], d["closed_loop_unstable_poles"]) == (0, 2)
    assert d["system"] == str(nyquist_response("10/(s*(s+1)*(s+2))").system)


def test_bode_json_document_against_the_closed_form():
    w = np.array([0.1, 1.0, 10.0])
    d = json.loads(json.dumps(system_bode("1/(s^0.5+1)", w[::-1]).as_dict()))
    assert set(d) == {"system", "omega", "mag_db", "phase_deg", "re", "im", "approximations", "notes", "units"}
    ref = 1 / ((1j * w) ** 0.5 + 1)
    assert d["omega"] == w.tolist()
    np.testing.assert_allclose(np.array(d["re"]) + 1j * np.array(d["im"]), ref, rtol=1e-12)
    np.testing.assert_allclose(d["mag_db"], 20 * np.log10(np.abs(ref)), rtol=1e-12)
    np.testing.assert_allclose(d["phase_deg"], np.degrees(np.angle(ref)), atol=1e-9)
    assert d["approximations"] == {} and d["notes"] == []


def test_nyquist_refuses_a_denominator_whose_lowest_terms_cancel():
    # s + 1 - exp(-s) vanishes at s = 0 (it is ~ 2 s there): a pole at the origin that the lowest-order terms
    # (1 - 1 = 0) do not show, so the low-frequency limit is not known: no count, and no error
    r = nyquist_response("1/(s + 1 - exp(-s))")
    assert r.encirclements is None and r.closed_loop_unstable is None
    assert np.all(np.isfinite(r.response))
