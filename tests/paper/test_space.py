"""The space of unknowns (issue 27 items 1-2): declarations and the generic verdict on planted tables."""
import pytest

from foanalysis.errors import ParameterError
from foanalysis.paper.space import (EDGE_FRACTION, margin_below, margin_to_interval, space_row,
                                    verdict_over_space)
from foanalysis.paper.unknowns import CLAIM_UNKNOWNS, UNKNOWNS, Unknown, unknowns_for, unknowns_table

BW = UNKNOWNS["inner_bandwidth"]
KD = UNKNOWNS["k_d"]
LAW = UNKNOWNS["adaptive_law"]


def test_every_unknown_declares_range_default_reason_and_source():
    # the list, at least
    for name in ("quadruped_model", "contact_softness", "gait_period", "inner_bandwidth", "io_realisation",
                 "fo_realisation", "adaptive_law", "k_d", "k_high", "steady_window"):
        u = UNKNOWNS[name]
        assert len(u.values) >= 2 and u.default in u.values
        assert len(u.why) > 40 and ("Sec." in u.source or "Fig." in u.source)
    for key, names in CLAIM_UNKNOWNS.items():
        assert names and all(n in UNKNOWNS for n in names), key
    assert unknowns_for("no such claim") == []
    assert [u.name for u in unknowns_for("fig__7_overshoot_of_io_aic")] == list(
        CLAIM_UNKNOWNS["fig__7_overshoot_of_io_aic"])
    table = unknowns_table()
    assert table.count("\n") == len(UNKNOWNS) + 1 and "inner-loop bandwidth" in table


@pytest.mark.parametrize("kw, match", [
    ({"values": ()}, "values of unknown"),
    ({"default": 3.0}, "default of unknown"),
    ({"values": (2.0, 1.0), "default": 1.0}, "ascending"),
])
def test_bad_unknown_declarations_raise(kw, match):
    base = dict(name="x", label="x", unit="s", values=(1.0, 2.0), default=1.0, why="w", source="Sec. 1")
    with pytest.raises(ParameterError, match=match):
        Unknown(**{**base, **kw})


def _planted(holds):
    return [space_row({"inner_bandwidth": w, "adaptive_law": law}, holds(w, law), 1.0)
            for w in BW.values for law in LAW.values]


def test_holds_everywhere_gives_holds():
    v = verdict_over_space(_planted(lambda w, law: True), [BW, LAW])
    assert v.verdict == "holds" and v.condition is None and v.n_settings == len(BW.values) * 2


def test_fails_everywhere_gives_does_not_hold():
    v = verdict_over_space(_planted(lambda w, law: False), [BW, LAW])
    assert v.verdict == "does not hold" and v.n_holds == 0


def test_threshold_along_one_unknown_gives_its_region():
    v = verdict_over_space(_planted(lambda w, law: w <= 200.0), [BW, LAW])
    assert v.verdict == "inconclusive"
    assert v.condition.startswith("holds for inner-loop bandwidth <= 200 rad/s")
    v = verdict_over_space(_planted(lambda w, law: w >= 450.0), [BW, LAW])
    assert v.condition.startswith("holds for inner-loop bandwidth >= 450 rad/s")
    rows = [space_row({"k_d": k}, 100.0 <= k <= 250.0) for k in KD.values]
    assert verdict_over_space(rows, [KD]).condition.startswith("holds for k_d in [100, 250] N/m")


def test_categorical_region_and_mixed_region():
    v = verdict_over_space(_planted(lambda w, law: law == "eq11"), [BW, LAW])
    assert v.condition.startswith("holds for adaptive law = eq11; not for eq7")
    # decided by neither unknown alone: the holding settings are listed
    v = verdict_over_space(_planted(lambda w, law: (w <= 150.0) == (law == "eq7")), [BW, LAW])
    assert v.verdict == "inconclusive" and v.condition.startswith("holds in 6 of 12 settings")
    v = verdict_over_space(_planted(lambda w, law: w == 150.0 and law == "eq7"), [BW, LAW])
    assert v.condition == "holds only at inner-loop bandwidth 150 rad/s, adaptive law eq7"


def test_settings_are_counted_once():
    # the default counted six times must not weigh six times
    rows = [space_row({"k_d": 484.0}, True)] * 6 + [space_row({"k_d": k}, False) for k in (25.0, 50.0, 100.0)]
    v = verdict_over_space(rows, [KD])
    assert (v.n_settings, v.n_holds) == (4, 1)
    with pytest.raises(ParameterError, match="twice with different outcomes"):
        verdict_over_space([space_row({"k_d": 1.0}, True), space_row({"k_d": 1.0}, False)])


def test_unmeasured_settings_are_counted_apart():
    rows = [space_row({"k_d": 1.0}, True), space_row({"k_d": 2.0}, None)]
    v = verdict_over_space(rows)
    assert v.verdict == "holds" and v.n_unmeasured == 1 and "not measured" in v.text()
    assert verdict_over_space([space_row({"k_d": 2.0}, None)]).verdict == "inconclusive"


def test_margin_and_near_edge():
    # FO-AIC 13.2 N against the accepted 7-13 N: 0.2 N outside, within 10 % of the 3 N tolerance
    m = margin_to_interval(13.2, (7.0, 13.0))
    assert m == pytest.approx(-0.2)
    v = verdict_over_space([space_row({"x": 1}, False, m)], scale=3.0, unit="N")
    assert v.verdict == "does not hold" and v.near_edge and "within 10 %" in v.text()
    far = verdict_over_space([space_row({"x": 1}, False, margin_to_interval(20.0, (7.0, 13.0)))], scale=3.0)
    assert not far.near_edge and far.margin == pytest.approx(-7.0)
    # the worst margin of a "holds" is the smallest
    v = verdict_over_space([space_row({"x": 1}, True, 2.0), space_row({"x": 2}, True, 0.25)], scale=3.0)
    assert v.margin == 0.25 and v.near_edge == (0.25 <= EDGE_FRACTION * 3.0)
    assert margin_below(49.0, 50.0) == 1.0 and margin_below(None, 50.0) is None
    assert margin_to_interval(float("nan"), (0, 1)) is None


@pytest.mark.parametrize("kw, match", [({"edge": 1.5}, "edge must be in"), ({"scale": 0.0}, "scale must be > 0")])
def test_bad_arguments_raise(kw, match):
    with pytest.raises(ParameterError, match=match):
        verdict_over_space([space_row({"x": 1}, True)], **kw)
    with pytest.raises(ParameterError, match="rows must be dicts"):
        verdict_over_space([{"holds": True}])


def test_quadruped_study_counts_the_default_setting_once():
    from foanalysis.paper.quadruped.study import SETTING_DEFAULTS, QuadrupedStudy

    def row(p, v, below):
        return {"group": p, "parameter": p, "value": v, "pd": {}, "fo": {}, "fo_below_pd": below}
    # the default (in every group) is the only setting where FO is below PD, plus one other
    rows = [row(p, SETTING_DEFAULTS[p], True) for p in ("period", "alpha", "b_d")]
    rows += [row("period", 0.4, False), row("alpha", 1.5, False), row("b_d", 25.0, True)]
    s = QuadrupedStudy(rows)
    assert len(s.unique_rows()) == 4
    assert s.fo_below_pd_fraction == pytest.approx(2 / 4)  # not 4/6


def test_region_names_the_value_every_holding_setting_shares():
    # a single holding setting is listed as it is
    v = verdict_over_space(_planted(lambda w, law: w == 150.0 and law == "eq7"), [BW, LAW])
    assert v.condition == "holds only at inner-loop bandwidth 150 rad/s, adaptive law eq7"
    # holds only at 150 rad/s, and there not for the softest k_d: neither unknown decides alone
    rows = [space_row({"inner_bandwidth": w, "k_d": k}, w == 150.0 and k != 25.0) for w in BW.values for k in KD.values]
    v = verdict_over_space(rows, [BW, KD])
    assert v.condition == "holds only where inner-loop bandwidth = 150 rad/s (6 of the 7 settings there)"


def test_region_names_every_shared_value():
    rows = [space_row({"inner_bandwidth": w, "adaptive_law": law, "k_d": k}, law == "eq7" and k == 100.0 and w <= 200.0)
            for w in BW.values for law in LAW.values for k in (50.0, 100.0)]
    v = verdict_over_space(rows, [BW, LAW, KD])
    assert v.condition == "holds only where adaptive law = eq7 and k_d = 100 N/m (2 of the 6 settings there)"
