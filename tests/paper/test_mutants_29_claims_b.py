"""Issue 29: the verdict functions of foanalysis.paper.claims on planted evidence.

Every expected verdict follows by construction from the evidence planted (a sample exactly on an
edge of the accepted interval, a tie between two ranked groups, a bound exactly 10 % off), read
against the documented wording ("within 10 %", "the smallest value of the higher group exceeds
the largest of the lower one", "1 % to 50 %"), on both sides of each edge.  Keys derived from
claim texts are re-derived by hand; counts by category against the independent count by kind.
The tolerances used are binary fractions (0.25, 0.5) where an edge must be hit exactly.
"""
import math

import pytest

import foanalysis.paper.claims as P
from foanalysis.errors import ParameterError

PV = P.PrintedValue("t", "test", 0.5, "N", 0.25, "test")  # accepted (0.25, 0.75), both exact in binary


# ---------------------------------------------------------------------- make_claim: keys and vocabulary
@pytest.mark.parametrize("text, key", [
    ("Fig. 7: FO-IC overshoot ~2 N", "fig__7__fo_ic_overshoot__2_n"),
    ("  sigma bound (eq. 12)!", "sigma_bound__eq__12"),
    ("k_d", "k_d"),
    ("ABC 123", "abc_123"),
])
def test_make_claim_key_is_the_lowercased_text_with_separators(text, key):
    assert P.make_claim(text, "", "", "holds", "r")["key"] == key


def test_make_claim_key_is_cut_at_sixty_characters():
    assert P.make_claim("a" * 100, "", "", "holds", "r")["key"] == "a" * 60
    long = "word " * 30  # 150 characters: the key keeps the first 60 of "word_word_..."
    key = P.make_claim(long, "", "", "holds", "r")["key"]
    assert len(key) == 60 and key == ("word_" * 12)[:60]
    # a separator falling just before the cut is not stripped again: only the text's own ends are
    assert P.make_claim("b" * 59 + " c", "", "", "holds", "r")["key"] == "b" * 59 + "_"
    # a key given is kept verbatim
    assert P.make_claim("Some claim", "", "", "holds", "r", key="Given-Key!")["key"] == "Given-Key!"


def test_make_claim_fields_and_category_vocabulary():
    c = P.make_claim("c", "printed", "measured", "partly", "why", source="Fig. 1", tolerance="t",
                     condition=None, category="erratum")
    assert c == {"claim": "c", "paper": "printed", "ours": "measured", "holds": None, "verdict": "partly",
                 "reason": "why", "key": "c", "kind": "paper", "source": "Fig. 1", "tolerance": "t",
                 "condition": None, "category": "erratum"}
    assert P.make_claim("c", "", "", "holds", "r")["category"] == "result"
    assert {v: P.make_claim("c", "", "", v, "r")["holds"] for v in P.VERDICTS} == {
        "holds": True, "partly": None, "does not hold": False, "inconclusive": None}
    with pytest.raises(ParameterError, match="category must be one of result, erratum, got 'typo'"):
        P.make_claim("c", "", "", "holds", "r", category="typo")


# ---------------------------------------------------------------------- counts
def _claims():
    mk = P.make_claim
    cl = [mk("a", "", "", "holds", "r"), mk("b", "", "", "holds", "r"), mk("c", "", "", "partly", "r"),
          mk("d", "", "", "does not hold", "r", category="erratum"),
          mk("e", "", "", "holds", "r", category="erratum"),
          mk("f", "", "", "holds", "r", kind="toolkit"),
          mk("g", "", "", "inconclusive", "r", kind="toolkit", category="erratum")]
    # rows of older reports: no kind (a paper claim), no category (a result)
    cl += [{"claim": "h", "verdict": "inconclusive"}, {"claim": "i", "verdict": "holds", "category": "erratum"}]
    return cl


def test_count_by_category_counts_the_paper_claims_only():
    zero = dict.fromkeys(P.VERDICTS, 0)
    n = P.count_by_category(_claims())
    assert list(n) == list(P.CATEGORIES) and all(list(v) == list(P.VERDICTS) for v in n.values())
    assert n == {"result": {**zero, "holds": 2, "partly": 1, "inconclusive": 1},
                 "erratum": {**zero, "holds": 2, "does not hold": 1}}
    assert P.count_by_category([]) == {"result": zero, "erratum": zero}


def test_count_by_category_adds_up_to_the_count_of_paper_claims():
    # independent: count_verdicts splits by kind only; the categories of the paper claims partition it
    cl = _claims()
    by_cat, by_kind = P.count_by_category(cl), P.count_verdicts(cl)
    for v in P.VERDICTS:
        assert sum(by_cat[c][v] for c in P.CATEGORIES) == by_kind["paper"][v]
    assert sum(by_kind["toolkit"].values()) == 2


# ---------------------------------------------------------------------- verdict_bound_accuracy
@pytest.mark.parametrize("approx, exact, verdict", [
    (1.0, 1.0, "holds"),  # exact: on the safe side
    (0.9, 1.0, "holds"), (1.1, 1.0, "partly"),  # exactly 10 % off: within 10 %
    (0.045, 0.05, "holds"), (0.055, 0.05, "partly"),  # the same at a sigma-sized bound
    (0.9 * (1 - 1e-9), 1.0, "does not hold"), (1.1 * (1 + 1e-9), 1.0, "does not hold"),
    (0.5, 1.0, "does not hold"), (2.0, 1.0, "does not hold"),
])
def test_bound_accuracy_within_ten_percent_includes_the_edge(approx, exact, verdict):
    assert P.verdict_bound_accuracy(approx, exact) == verdict


@pytest.mark.parametrize("approx, verdict", [(0.5, "holds"), (1.5, "partly"), (0.25, "does not hold"),
                                             (1.75, "does not hold"), (1.0 - 2**-20, "holds"),
                                             (1.0 + 2**-20, "partly")])
def test_bound_accuracy_with_a_binary_tolerance(approx, verdict):
    # rel_tol = 0.5 and these quotients are exact in binary: the edge itself is within
    assert P.verdict_bound_accuracy(approx, 1.0, rel_tol=0.5) == verdict


# ---------------------------------------------------------------------- verdict_value and PrintedValue
@pytest.mark.parametrize("measured, verdict", [(0.25, "holds"), (0.75, "holds"), (0.5, "holds"),
                                               (0.25 - 2**-30, "does not hold"), (0.75 + 2**-30, "does not hold"),
                                               (None, "inconclusive"), (math.nan, "inconclusive"),
                                               (math.inf, "inconclusive"), (-math.inf, "inconclusive")])
def test_verdict_value_edges(measured, verdict):
    assert P.verdict_value(measured, PV) == verdict


def test_printed_value_texts():
    assert PV.interval == (0.25, 0.75)
    assert PV.printed == "~0.5 N"
    assert PV.tolerance_text == "accepted 0.25-0.75 N: test"
    rng = P.PrintedValue("r", "s", (0.2, 0.3), "N", 0.05, "why")
    assert rng.printed == "0.2-0.3 N" and rng.tolerance_text == "accepted 0.15-0.35 N: why"
    # a tolerance wider than the value: the accepted range starts at 0 in the text
    small = P.PrintedValue("s", "s", 0.02, "N", 0.05, "why")
    assert small.tolerance_text == "accepted 0-0.07 N: why"
    assert small.accepts(-0.01) and not small.accepts(None)


# ---------------------------------------------------------------------- verdict_all / over_conditions
def test_verdict_all_reads_truthiness_of_any_iterable():
    assert P.verdict_all(iter([1, 2.0, "x"])) == "holds"
    assert P.verdict_all(x > 5 for x in range(3)) == "does not hold"
    assert P.verdict_all([0, 1]) == "partly"
    assert P.verdict_all([True]) == "holds"


@pytest.mark.parametrize("empty", [[], (), iter(())])
def test_verdict_all_refuses_no_flags_with_the_reason(empty):
    with pytest.raises(ParameterError, match="^flags must not be empty$"):
        P.verdict_all(empty)


def test_verdict_over_conditions_keeps_the_given_order_and_refuses_nothing():
    v, cond = P.verdict_over_conditions({"z": False, "b": True, "a": True, "c": False}, "adaptive law")
    assert (v, cond) == ("inconclusive", "holds for adaptive law b, a; not for z, c")
    assert P.verdict_over_conditions({"only": True}, "x") == ("holds", None)
    assert P.verdict_over_conditions({"only": False}, "x") == ("does not hold", None)
    # truthiness, as verdict_all
    assert P.verdict_over_conditions({"a": 1, "b": 0}, "x")[0] == "inconclusive"
    with pytest.raises(ParameterError, match="^outcomes must not be empty$"):
        P.verdict_over_conditions({}, "x")


# ---------------------------------------------------------------------- verdict_param_interval
def test_param_interval_refuses_no_samples_with_the_reason():
    with pytest.raises(ParameterError, match="^values must not be empty$"):
        P.verdict_param_interval([], [], PV, "k_d", "N/m")


@pytest.mark.parametrize("y, verdict, rng", [(0.5, "holds", (3.0, 3.0)), (0.75, "holds", (3.0, 3.0)),
                                             (0.8, "does not hold", None), (0.2, "does not hold", None)])
def test_param_interval_single_sample(y, verdict, rng):
    v, cond, r = P.verdict_param_interval([3.0], [y], PV, "k_d", "N/m")
    assert (v, cond, r) == (verdict, None, rng)


def test_param_interval_holds_over_the_whole_sampled_range_in_any_order():
    # every sample accepted: the range is the parameter's first to last value, not a measured value
    x, y = [10.0, 2.0, 6.0], [0.3, 0.7, 0.5]
    assert P.verdict_param_interval(x, y, PV, "k_d", "N/m") == ("holds", None, (2.0, 10.0))
    assert P.verdict_param_interval(x[::-1], y[::-1], PV, "k_d", "N/m") == ("holds", None, (2.0, 10.0))
    # samples exactly on both edges are accepted; a flat segment on an edge is no crossing
    assert P.verdict_param_interval([0.0, 1.0, 2.0], [0.25, 0.25, 0.75], PV, "k", "")[0] == "holds"
    assert P.verdict_param_interval([0.0, 1.0], [0.75, 0.75], PV, "k", "") == ("holds", None, (0.0, 1.0))


def test_param_interval_sample_on_the_edge_counts_as_inside():
    # accepted at x = 0 only (y = 0.75, the upper edge), outside at x = 1, 2: consistent at that point
    v, cond, rng = P.verdict_param_interval([0.0, 1.0, 2.0], [0.75, 1.0, 2.0], PV, "k_d", "N/m")
    assert (v, cond, rng) == ("inconclusive", "consistent for k_d in [0, 0] N/m", (0.0, 0.0))
    v, cond, rng = P.verdict_param_interval([0.0, 1.0, 2.0], [0.0, 0.1, 0.25], PV, "k_d", "N/m")
    assert (v, cond, rng) == ("inconclusive", "consistent for k_d in [2, 2] N/m", (2.0, 2.0))


def test_param_interval_interpolates_crossings_of_either_edge_either_way():
    # y falls linearly from 1 to 0 over x in [0, 4]: inside for y in [0.25, 0.75], x in [1, 3]
    v, cond, rng = P.verdict_param_interval([0.0, 4.0], [1.0, 0.0], PV, "b_d", "Ns/m")
    assert v == "inconclusive" and rng == pytest.approx((1.0, 3.0), abs=1e-12)
    assert cond == "consistent for b_d in [1, 3] Ns/m"
    # rising into the interval and staying: from the lower crossing to the last sample
    v, cond, rng = P.verdict_param_interval([0.0, 1.0, 2.0], [0.0, 0.5, 0.6], PV, "k", "")
    assert v == "inconclusive" and rng == pytest.approx((0.5, 2.0))
    # leaving upwards in the middle and coming back: one range over both visits
    v, cond, rng = P.verdict_param_interval([0.0, 1.0, 2.0, 3.0], [0.5, 1.5, 1.5, 0.5], PV, "k", "")
    assert v == "inconclusive" and rng == pytest.approx((0.0, 3.0))
    # passing over the interval between two samples outside it on the same side: nothing
    assert P.verdict_param_interval([0.0, 1.0], [0.8, 5.0], PV, "k", "") == ("does not hold", None, None)


def test_param_interval_condition_uses_meaningful_rounding():
    # y = x / 300 meets the interval for x in [75, 225]: printed with three significant digits
    x = [0.0, 100.0, 300.0]
    v, cond, _ = P.verdict_param_interval(x, [xi / 300.0 for xi in x], PV, "k_d", "N/m")
    assert cond == "consistent for k_d in [75, 225] N/m"


# ---------------------------------------------------------------------- verdict_ranking
@pytest.mark.parametrize("values, expected", [
    ({"a": 2.0, "b": 2.0}, ("does not hold", 0, 1)),  # a tie between two ranked groups is not an order
    ({"a": 2.0 + 1e-12, "b": 2.0}, ("holds", 1, 1)),
    ({"a": 1.0, "b": 2.0}, ("does not hold", 0, 1)),
])
def test_ranking_needs_a_strict_step(values, expected):
    assert P.verdict_ranking((("a",), ("b",)), values) == expected


def test_ranking_compares_the_lowest_of_the_higher_group_with_the_highest_of_the_lower():
    groups = (("a", "b"), ("c", "d"), ("e",))
    # a, b above c, d except that b ties with the highest of the lower group: first step not ordered
    vals = {"a": 10.0, "b": 5.0, "c": 5.0, "d": 1.0, "e": 0.5}
    assert P.verdict_ranking(groups, vals) == ("partly", 1, 2)
    vals["b"] = 5.5
    assert P.verdict_ranking(groups, vals) == ("holds", 2, 2)
    # the last group's highest equals the middle group's lowest
    vals["e"] = 1.0
    assert P.verdict_ranking(groups, vals) == ("partly", 1, 2)
    # the paper's Fig. 7 ranking on its own printed numbers: ties inside groups, steps between them
    printed = {k: pv.value for k, pv in P.FIG7_OVERSHOOT_N.items()}
    assert P.verdict_ranking(P.FIG7_RANKING, printed) == ("holds", 3, 3)


# ---------------------------------------------------------------------- band coverage and slight gain edges
@pytest.mark.parametrize("ok, verdict", [((0.1, 100.0), "holds"),  # exactly the band: covered
                                         ((0.05, 100.0), "holds"), ((0.1, 200.0), "holds"),
                                         ((0.1, 99.0), "partly"), ((0.2, 100.0), "partly"),
                                         ((100.0, 1e3), "partly"), ((0.01, 0.1), "partly"),  # touching
                                         ((), "does not hold")])
def test_band_coverage_edges(ok, verdict):
    assert P.verdict_band_coverage(ok, (0.1, 100.0)) == verdict


@pytest.mark.parametrize("gains, verdict", [([0.01, 0.5], "holds"), ([0.25], "holds"),  # "1 % to 50 %"
                                            ([0.25, 0.0], "does not hold"), ([0.25, 0.75], "does not hold")])
def test_slight_gain_band_includes_its_ends(gains, verdict):
    assert P.SLIGHT_GAIN == (0.01, 0.5)
    assert P.verdict_slight_gain(gains) == verdict


# ---------------------------------------------------------------------- fig. 11 and fmt
@pytest.mark.parametrize("peak, verdict", [(49.999, "holds"), (50.0, "does not hold"), (None, "inconclusive"),
                                           (math.nan, "inconclusive"), (-1.0, "holds")])
def test_fig11_fo_bound_is_strict(peak, verdict):
    assert P.fig11_fo_peak_verdict(peak) == verdict


@pytest.mark.parametrize("x, digits, text", [(0.95 + 1e-16, 3, "0.95"), (123456.0, 3, "1.23e5"), (2.5e-5, 2, "2.5e-5"),
                                             (-math.inf, 3, "-inf"), (False, 3, "False"), (7, 1, "7")])
def test_fmt_more_cases(x, digits, text):
    assert P.fmt(x, digits) == text


# ---------------------------------------------------------------------- messages and defaults (the reader's words)
def test_make_claim_defaults_are_empty_for_exact_or_qualitative_claims():
    c = P.make_claim("c", "p", "o", "holds", "r")
    assert (c["source"], c["tolerance"], c["condition"], c["kind"], c["category"]) == ("", "", None, "paper", "result")


def test_vocabulary_messages_list_every_allowed_word():
    with pytest.raises(ParameterError) as e:
        P.make_claim("x", "p", "o", "maybe", "r")
    assert str(e.value) == "verdict must be one of holds, partly, does not hold, inconclusive, got 'maybe'"
    with pytest.raises(ParameterError) as e:
        P.make_claim("x", "p", "o", "holds", "r", kind="other")
    assert str(e.value) == "kind must be one of paper, toolkit, got 'other'"
    with pytest.raises(ParameterError) as e:
        P.verdict_fraction(4, 3)
    assert str(e.value) == "need 0 <= n_ok <= n and n > 0, got n_ok=4, n=3"


@pytest.mark.parametrize("x, text", [(0.123456, "0.123"), (1234.5, "1.23e3"), (math.inf, "inf"), (math.nan, "n/a"),
                                     (None, "n/a")])
def test_fmt_default_is_three_significant_digits(x, text):
    assert P.fmt(x) == text


@pytest.mark.parametrize("seqs, increasing, tol, expected", [
    ({"x": [1.0, 0.5]}, True, 0.0, ("does not hold", ["x"])),  # by default no step back is accepted
    ({"x": [1.0, 0.75, 2.0]}, True, 0.5, ("holds", [])),
    ({"x": [1.0, 0.25]}, True, 0.5, ("does not hold", ["x"])),
    # "a fall of less than this is numerical noise" (OVERSHOOT_NOISE_N): a fall of exactly tol is not
    ({"x": [1.0, 0.75]}, True, 0.25, ("does not hold", ["x"])), ({"x": [1.0, 1.25]}, False, 0.25, ("does not hold", ["x"])),
    ({"x": [1.0, 0.875]}, True, 0.25, ("holds", [])), ({"x": [1.0, 1.125]}, False, 0.25, ("holds", [])),
    ({"x": [1.0, 1.5]}, False, 0.0, ("does not hold", ["x"])),
    ({"a": [3.0, 2.0], "b": [1.0, 2.0], "c": [5.0, 5.5]}, False, 0.25, ("partly", ["b", "c"])),
])
def test_verdict_monotonic_tolerance_and_direction(seqs, increasing, tol, expected):
    assert P.verdict_monotonic(seqs, increasing=increasing, tol=tol) == expected


def test_verdict_monotonic_defaults_to_increasing_without_tolerance():
    assert P.verdict_monotonic({"x": [1.0, 0.5]}) == ("does not hold", ["x"])
    assert P.verdict_monotonic({"x": [1.0, 0.999]}) == ("does not hold", ["x"])
    assert P.verdict_monotonic({"x": [0.5, 1.0]}) == ("holds", [])
