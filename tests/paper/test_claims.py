"""foanalysis.paper.claims: every verdict function on measurements just inside and just outside its tolerance."""
import math

import pytest

from foanalysis.paper import claims as P

EPS = 1e-6


def _values():
    return sorted(P.PRINTED.values(), key=lambda pv: pv.key)


@pytest.mark.parametrize("pv", _values(), ids=lambda pv: pv.key)
def test_printed_value_accepts_just_inside_and_refuses_just_outside(pv):
    lo, hi = (pv.value, pv.value) if not isinstance(pv.value, tuple) else pv.value
    for edge, inward in ((lo - pv.tol, +1), (hi + pv.tol, -1)):
        assert P.verdict_value(edge + inward * EPS, pv) == "holds"
        assert P.verdict_value(edge - inward * EPS, pv) == "does not hold"
    assert P.verdict_value(float("nan"), pv) == "inconclusive"
    assert P.verdict_value(None, pv) == "inconclusive"
    assert pv.reason and pv.source and pv.unit


@pytest.mark.parametrize("controller, printed, half_step", [
    # the paper prints 30, 15, 15, 10 N (multiples of 5 N) and 2, 2 N (to 1 N); +0.5 N line-reading precision
    ("io-aic", 30.0, 2.5), ("fuzzy-io-aic", 15.0, 2.5), ("io-ic", 15.0, 2.5), ("fo-aic", 10.0, 2.5),
    ("fuzzy-fo-aic", 2.0, 0.5), ("fo-ic", 2.0, 0.5),
])
def test_fig7_tolerances_follow_from_the_printed_rounding(controller, printed, half_step):
    pv = P.FIG7_OVERSHOOT_N[controller]
    assert pv.value == printed
    assert pv.interval == pytest.approx((printed - half_step - 0.5, printed + half_step + 0.5))
    # the old max(3 N, 50 %) rule accepted 45 % of the printed value (and 0.9 N for a printed 2 N); not any more
    assert P.verdict_value(0.45 * printed, pv) == "does not hold"


def test_fig8_tolerances_are_the_rounding_intervals_of_the_printed_digits():
    assert P.FIG8_AIC.interval == pytest.approx((0.035, 0.045))  # values that print as 0.04
    assert P.FIG8_IC.interval == pytest.approx((0.15, 0.35))  # 0.2-0.3 widened by half a step of 0.1
    assert P.FIG11_PD.interval == pytest.approx((65.0, 75.0))  # 'about 70 N', rounded to tens


@pytest.mark.parametrize("measured, verdict", [(64.9, "does not hold"), (65.1, "holds"), (74.9, "holds"),
                                               (75.1, "does not hold"), (float("nan"), "inconclusive")])
def test_fig11_pd_verdict(measured, verdict):
    assert P.fig11_pd_peak_verdict(measured) == verdict


@pytest.mark.parametrize("measured, verdict", [(49.99, "holds"), (50.0, "does not hold"), (50.01, "does not hold"),
                                               (None, "inconclusive")])
def test_fig11_fo_verdict_is_a_strict_bound(measured, verdict):
    assert P.fig11_fo_peak_verdict(measured) == verdict


def test_verdict_over_conditions_names_where_it_holds():
    assert P.verdict_over_conditions({"a": True, "b": True}, "law") == ("holds", None)
    assert P.verdict_over_conditions({"a": False, "b": False}, "law") == ("does not hold", None)
    v, cond = P.verdict_over_conditions({"gl": True, "eq10": False, "beta": True}, "the FO realisation")
    assert v == "inconclusive"
    assert cond == "holds for the FO realisation gl, beta; not for eq10"
    with pytest.raises(ValueError):
        P.verdict_over_conditions({}, "x")


def test_verdict_param_interval_interpolates_the_accepted_range():
    pv = P.PrintedValue("t", "test", 0.5, "N", 0.1, "test")
    x = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
    y = [xi / 10.0 for xi in x]  # y = x/10 crosses 0.4 at x = 4, 0.6 at x = 6
    v, cond, (lo, hi) = P.verdict_param_interval(x, y, pv, "k_d", "N/m")
    assert v == "inconclusive" and (lo, hi) == pytest.approx((4.0, 6.0))
    assert cond == "consistent for k_d in [4, 6] N/m"
    # just outside on every sample and no crossing: does not hold
    v, cond, rng = P.verdict_param_interval(x, [0.6 + EPS + xi for xi in x], pv, "k_d", "N/m")
    assert (v, cond, rng) == ("does not hold", None, None)
    # just inside everywhere: holds
    v, _, _ = P.verdict_param_interval(x, [0.6 - EPS] * len(x), pv, "k_d", "N/m")
    assert v == "holds"
    # a segment that crosses the interval between two samples outside it still gives a range
    v, cond, (lo, hi) = P.verdict_param_interval([0.0, 1.0], [0.0, 1.0], pv, "x", "")
    assert v == "inconclusive" and (lo, hi) == pytest.approx((0.4, 0.6))


def test_verdict_ranking_counts_ordered_steps_with_ties():
    groups = (("a",), ("b", "c"), ("d",))
    assert P.verdict_ranking(groups, {"a": 3, "b": 2, "c": 2.5, "d": 1}) == ("holds", 2, 2)
    assert P.verdict_ranking(groups, {"a": 3, "b": 2, "c": 3.1, "d": 1}) == ("partly", 1, 2)
    assert P.verdict_ranking(groups, {"a": 0, "b": 2, "c": 2, "d": 5}) == ("does not hold", 0, 2)


def test_verdict_monotonic_with_a_tolerance():
    assert P.verdict_monotonic({"x": [1, 2, 3]})[0] == "holds"
    assert P.verdict_monotonic({"x": [1, 2, 2 - 0.04]}, tol=0.05)[0] == "holds"
    assert P.verdict_monotonic({"x": [1, 2, 2 - 0.06]}, tol=0.05) == ("does not hold", ["x"])
    assert P.verdict_monotonic({"x": [1, 2], "y": [2, 1]}) == ("partly", ["y"])
    assert P.verdict_monotonic({"y": [3, 2, 1]}, increasing=False)[0] == "holds"


@pytest.mark.parametrize("flags, verdict", [([True, True], "holds"), ([False], "does not hold"),
                                            ([True, False], "partly")])
def test_verdict_all(flags, verdict):
    assert P.verdict_all(flags) == verdict


def test_verdict_fraction_bounds():
    assert [P.verdict_fraction(k, 3) for k in (0, 1, 3)] == ["does not hold", "partly", "holds"]
    for bad in ((4, 3), (-1, 3), (0, 0)):
        with pytest.raises(ValueError):
            P.verdict_fraction(*bad)


def test_make_claim_keeps_the_old_keys_and_checks_its_vocabulary():
    c = P.make_claim("x", "p", "o", "inconclusive", "r", kind="toolkit", condition="holds for y")
    assert set(c) >= {"claim", "paper", "ours", "holds", "verdict", "reason", "kind", "source", "tolerance",
                      "condition", "key"}
    assert c["holds"] is None and c["kind"] == "toolkit"
    assert P.make_claim("x", "p", "o", "holds", "r")["holds"] is True
    assert P.make_claim("x", "p", "o", "does not hold", "r")["holds"] is False
    with pytest.raises(ValueError, match="verdict must be one of"):
        P.make_claim("x", "p", "o", "maybe", "r")
    with pytest.raises(ValueError, match="kind must be one of"):
        P.make_claim("x", "p", "o", "holds", "r", kind="other")


def test_count_verdicts_separates_paper_and_toolkit():
    cl = [P.make_claim("a", "", "", "holds", "r"), P.make_claim("b", "", "", "partly", "r"),
          P.make_claim("c", "", "", "holds", "r", kind="toolkit")]
    n = P.count_verdicts(cl)
    assert n["paper"] == {"holds": 1, "partly": 1, "does not hold": 0, "inconclusive": 0}
    assert n["toolkit"]["holds"] == 1 and sum(n["toolkit"].values()) == 1


def test_eq4_and_its_inverse():
    # k_d = k_e splits the desired force in half (eq. 4 with x = x_e)
    assert P.eq4_steady_error(8000.0, 8000.0) == pytest.approx(15.0)
    for e in (0.15, 0.2, 0.3, 1.0):
        assert P.eq4_steady_error(P.eq4_k_d_for_error(e, 8508.0), 8508.0) == pytest.approx(e)


@pytest.mark.parametrize("x, text", [(0.9500000000000001, "0.95"), (3.9e7, "3.9e7"), (1e-5, "1e-5"), (None, "n/a"),
                                     (float("nan"), "n/a"), (True, "True"), (184.0, "184")])
def test_fmt_rounds_to_meaning(x, text):
    assert P.fmt(x) == text


def test_text_errata_carry_evidence():
    eqs = {e["equation"] for e in P.TEXT_ERRATA}
    assert {"1", "17 (S)", "Sec. 4.2 (k_d)", "6 (m_d)"} <= eqs
    for e in P.TEXT_ERRATA:
        assert e["printed"] and e["correct"] and e["evidence"] and e["printed"] != e["correct"]


def test_import_is_light():
    import subprocess
    import sys

    code = "import foanalysis.paper.claims, sys; print(any(m in sys.modules for m in ('numpy', 'sympy', 'scipy')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "False"
    assert math.isfinite(P.F_D_N)


@pytest.mark.parametrize("approx, verdict", [(0.9 + EPS, "holds"), (0.9 - EPS, "does not hold"), (1.0, "holds"),
                                             (1.1 - EPS, "partly"), (1.1 + EPS, "does not hold")])
def test_verdict_bound_accuracy_around_ten_percent(approx, verdict):
    assert P.BOUND_REL_TOL == 0.10
    assert P.verdict_bound_accuracy(approx, 1.0) == verdict


@pytest.mark.parametrize("gains, verdict", [([0.01 + EPS, 0.5 - EPS], "holds"), ([0.01 - EPS], "does not hold"),
                                            ([0.5 + EPS], "does not hold"), ([0.2, -0.016], "does not hold")])
def test_verdict_slight_gain_inside_and_outside(gains, verdict):
    assert P.verdict_slight_gain(gains) == verdict


@pytest.mark.parametrize("ok, verdict", [((0.1 - EPS, 100 + EPS), "holds"), ((0.1 + EPS, 100.0), "partly"),
                                         ((0.01, 0.1 - EPS), "does not hold"), ((100 + EPS, 1e3), "does not hold"),
                                         (None, "does not hold")])
def test_verdict_band_coverage(ok, verdict):
    assert P.verdict_band_coverage(ok, (0.1, 100.0)) == verdict
