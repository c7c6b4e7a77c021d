"""Verdicts over the unknowns in the report (issue 27): overrides, errata counted apart, the committed
report's space verdicts, and the contact_unknowns analysis against the simulator it wraps."""
import json
import math
import os

import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.paper.claims import count_by_category, make_claim
from foanalysis.report.build import apply_overrides
from foanalysis.report.section import Section

REPORTS = os.path.join(os.path.dirname(__file__), "..", "..", "reports")


def _claims():
    return [make_claim("A", "p", "ours A", "partly", "why A", key="a"),
            make_claim("B", "p", "ours B", "holds", "why B", key="b", category="erratum"),
            make_claim("C", "p", "ours C", "does not hold", "why C", key="c", kind="toolkit")]


def test_overrides_replace_the_verdict_in_place_and_keep_the_default():
    claims = _claims()
    space = Section("unknowns", "t", "", {"overrides": {
        "a": {"reached": True, "verdict": "inconclusive", "condition": "holds for k_d <= 100 N/m", "ours": "over k_d",
              "reason": "judged over k_d.", "space": {"n_settings": 3}},
        "zz": {"reached": True, "verdict": "holds", "condition": None, "ours": "", "reason": ""}}})
    missing = apply_overrides([Section("s", "t", "", {}, claims), space])
    a = claims[0]
    assert missing == ["zz"]
    assert (a["verdict"], a["holds"], a["condition"]) == ("inconclusive", None, "holds for k_d <= 100 N/m")
    assert a["default_setting_verdict"] == "partly" and a["default_setting_ours"] == "ours A"
    assert a["ours"].startswith("over k_d") and "ours A" in a["ours"] and a["judged_over_unknowns"] is True
    assert claims[1]["verdict"] == "holds" and "default_setting_verdict" not in claims[1]


def test_quick_without_the_cache_marks_the_claims_and_keeps_their_verdicts():
    claims = _claims()
    apply_overrides([Section("s", "t", "", {}, claims), Section("u", "t", "", {"overrides": {"a": {"reached": False}}})])
    assert claims[0]["verdict"] == "partly" and claims[0]["judged_over_unknowns"] is False
    assert claims[0]["reason"].startswith("Quick mode: not judged over the unknowns")


def test_errata_are_counted_apart_from_results():
    counts = count_by_category(_claims())
    assert counts["result"]["partly"] == 1 and sum(counts["result"].values()) == 1
    assert counts["erratum"]["holds"] == 1 and sum(counts["erratum"].values()) == 1  # the toolkit check: neither
    with pytest.raises(ParameterError, match="category must be one of result, erratum, got 'typo'"):
        make_claim("x", "p", "o", "holds", "r", category="typo")


def _committed():
    with open(os.path.join(REPORTS, "numbers.json")) as fh:
        return json.load(fh)


def test_committed_report_space_verdicts_are_consistent():
    numbers = _committed()
    judged = [c for c in numbers["claims"] if c.get("space")]
    assert len(judged) >= 20
    for c in judged:
        s = c["space"]
        if c["verdict"] == "holds":  # the study behind a "holds" has no setting where the claim fails
            assert s["n_holds"] == s["n_settings"] > 0, c["key"]
        elif c["verdict"] == "does not hold":
            assert s["n_holds"] == 0 < s["n_settings"], c["key"]
        else:
            assert c["verdict"] == "inconclusive" and 0 < s["n_holds"] < s["n_settings"] and c["condition"], c["key"]
        for r in s.get("rows") or []:  # unique settings only
            assert sum(q["setting"] == r["setting"] for q in s["rows"]) == 1
    # the stability claim is judged on the sampled loop, not on the phase margin
    stab = next(c for c in judged if c["key"].startswith("lowering_the_order_makes_the_contact_more_stable"))
    lims = numbers["sections"]["unknowns"]["stability_largest_stable_k_e"]
    for model, row in zip(("exact_eq10", "simulated_gl"), stab["space"]["rows"]):
        seq = [lims[model][a] for a in sorted(lims[model], key=float)]
        assert row["holds"] == all(b <= a for a, b in zip(seq, seq[1:]))
    # errata and results counted apart, and together they are the claims of the paper
    cats = numbers["counts"]["paper_by_category"]
    assert sum(map(sum, (v.values() for v in cats.values()))) == sum(c["kind"] == "paper" for c in numbers["claims"])
    assert sum(cats["erratum"].values()) >= 10


def test_contact_unknowns_matches_the_simulator_it_wraps():
    from foanalysis.paper.simulation import compare_controllers
    from foanalysis.paper.simulation.loop import InnerLoop, simulate_batch
    from foanalysis.paper.simulation.api import run_group
    from foanalysis.paper.space_analysis import CONTACT_UNKNOWNS, EQ11_FACTOR, output_name

    c = {k: np.array(v) for k, v in {"inner_bandwidth": [600.0, 200.0], "k_d": [484.0, 100.0], "eq11": [0.0, 1.0],
                                     "sigma": [0.05, 0.05], "alpha": [1.3, 1.3], "k_high": [2e4, 2e4]}.items()}
    opts = {"fo_realisation": "gl", "io_realisation": "zoh", "environment": "paper", "t_end": 0.6, "defuzz": "centroid"}
    out = CONTACT_UNKNOWNS.compute(opts, c)
    ref = compare_controllers(sigma=0.05, t_end=0.6)  # the default setting: 600 rad/s, k_d = 484, eq. 7's gain
    for i, name in enumerate(ref.controller):
        assert out[output_name(name, "overshoot_N")][0] == pytest.approx(float(ref.metrics["overshoot_N"][i]), rel=1e-9)
    # the second point: 200 rad/s servo, k_d = 100, eq. 11's factor on sigma
    res = simulate_batch([run_group("io-aic", 0.05 * EQ11_FACTOR, 2.0, 0.0, "gl"), run_group("io-ic", 0.0, 2.0, 100.0, "gl")],
                         t_end=0.6, inner=InnerLoop(kp=200.0 ** 2, kv=400.0))
    assert out[output_name("io-aic", "overshoot_N")][1] == pytest.approx(float(res.metrics["overshoot_N"][0]), rel=1e-9)
    assert out[output_name("io-ic", "overshoot_N")][1] == pytest.approx(float(res.metrics["overshoot_N"][1]), rel=1e-9)
    # IO by GL is the FO controller's GL scheme at alpha = 2
    out_gl = CONTACT_UNKNOWNS.compute(dict(opts, io_realisation="gl"), {k: v[:1] for k, v in c.items()})
    gl2 = compare_controllers(sigma=0.05, t_end=0.6, alpha=2.0, controllers=("fo-aic",))
    assert out_gl[output_name("io-aic", "overshoot_N")][0] == pytest.approx(float(gl2.metrics["overshoot_N"][0]),
                                                                             rel=1e-9)
    assert math.isnan(out[output_name("io-aic", "p2p_ramp_N")][0])  # no 6-8 s window in a 0.6 s run


def test_per_run_servo_gains_are_validated():
    from foanalysis.paper.simulation.api import run_group
    from foanalysis.paper.simulation.loop import simulate_batch

    with pytest.raises(ParameterError, match="inner_kp"):
        simulate_batch([run_group("io-ic", 0.0, 2.0, 100.0, "gl")], t_end=0.04, per_run={"inner_kp": [-1.0]})
    with pytest.raises(ParameterError, match=r"per_run\['inner_kv'\] must have one value per run"):
        simulate_batch([run_group("io-ic", 0.0, 2.0, 100.0, "gl")], t_end=0.04, per_run={"inner_kv": [1.0, 2.0]})


def test_contact_unknowns_defuzzification_touches_the_fuzzy_rows_only():
    from foanalysis.paper.simulation.controllers import CONTROLLER_NAMES
    from foanalysis.paper.space_analysis import CONTACT_UNKNOWNS, output_name

    c = {k: np.array([v]) for k, v in {"inner_bandwidth": 600.0, "k_d": 484.0, "eq11": 0.0, "sigma": 0.05,
                                        "alpha": 1.3, "k_high": 2e4}.items()}
    opts = {"fo_realisation": "gl", "io_realisation": "zoh", "environment": "paper", "t_end": 0.6}
    cen = CONTACT_UNKNOWNS.compute(dict(opts, defuzz="centroid"), c)
    wei = CONTACT_UNKNOWNS.compute(dict(opts, defuzz="weighted"), c)
    for name in CONTROLLER_NAMES:
        k = output_name(name, "overshoot_N")
        assert (cen[k][0] == wei[k][0]) == (not name.startswith("fuzzy")), name
