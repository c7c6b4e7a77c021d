"""The last three claims of issue 27 over the unknowns (report/space_claims_more.py): Fig. 3's slight tracking
gain, the sigma bound against the simulated loop, the landing of Fig. 11; each verdict function on planted
evidence giving each of the three verdicts, the margins and the near-edge flag; the aic_unknowns analysis
against the Fig. 3 scenario it stands for."""
import math

import numpy as np

import pytest

from foanalysis.paper import claims as P
from foanalysis.paper.space_analysis import EQ11_FACTOR, output_name
from foanalysis.paper.unknowns import CLAIM_UNKNOWNS, UNKNOWNS
from foanalysis.report import space_claims_more as M


# ------------------------------------------------------------------ Fig. 3 tracking
def _f3_recs(rms_of, fos=("gl", "eq10"), ws=(200.0, 600.0)):
    """rms_of(fo, io, w, force) -> (FO-AIC at 1.1, FO-AIC at 1.9, IO-AIC) RMS errors."""
    out = []
    for fo, io in [(f, "zoh") for f in fos] + [("gl", "gl")]:
        for w in ws:
            for law in (0.0, 1.0):
                for f in M.FIG3_FORCES:
                    lo, hi, io_rms = rms_of(fo, io, w, f)
                    for a, x in ((1.1, lo), (1.9, hi)):
                        out.append({"fo_realisation": fo, "io_realisation": io, "inner_bandwidth": w, "eq11": law,
                                    "force": f, "alpha": a, output_name("fo-aic", "track_rms_N"): x,
                                    output_name("io-aic", "track_rms_N"): io_rms})
    return out


def test_fig3_tracking_holds_when_both_readings_give_a_slight_gain():
    v = M.fig3_tracking_claim(_f3_recs(lambda fo, io, w, f: (0.9, 1.0, 1.2)))  # gains 10 % and 25 %
    # orders: 2 bandwidths x (gl: 2 laws, eq10: 1); against IO-AIC: 2 bandwidths x 2 laws x (gl/zoh, eq10/zoh, gl/gl)
    assert v.verdict == "holds" and v.n_settings == 2 * 3 + 2 * 2 * 3
    assert v.margin == pytest.approx(9.0)  # the 10 % gain, 9 points above the band's 1 %
    assert v.scale == pytest.approx(1.0) and not v.near_edge


def test_fig3_tracking_does_not_hold_when_the_orders_tie_and_io_aic_is_far_worse():
    # the default setting's picture: the lower order 1.6 % worse, IO-AIC's error 100 times FO-AIC's
    v = M.fig3_tracking_claim(_f3_recs(lambda fo, io, w, f: (0.0030, 0.00295, 0.31)))
    assert v.verdict == "does not hold"
    assert v.margin == pytest.approx(100 * (1 - 0.0030 / 0.00295) - 1.0)  # the orders' -1.7 %, 2.7 points short


def test_fig3_tracking_inconclusive_names_the_reading_and_flags_the_edge():
    v = M.fig3_tracking_claim(_f3_recs(lambda fo, io, w, f: (0.9895, 1.0, 10.0)))  # 1.05 % against 1.9; 90 % vs IO
    assert v.verdict == "inconclusive"
    assert v.region == "holds for Fig. 3 tracking comparison = orders; not for io_aic"
    assert v.margin == pytest.approx(0.05) and v.near_edge  # 0.05 points above 1 %: within 10 % of it


def test_fig3_tracking_one_profile_failing_fails_the_setting_and_a_missing_run_is_unmeasured():
    def rms(fo, io, w, f):
        return (1.1, 1.0, 1.0) if (f == "sine" and w == 200.0) else (0.9, 1.0, 1.2)  # both readings fail there
    v = M.fig3_tracking_claim(_f3_recs(rms))
    assert v.verdict == "inconclusive" and v.region.startswith("holds for inner-loop bandwidth >= 600 rad/s")
    recs = _f3_recs(lambda fo, io, w, f: (0.9, 1.0, 1.2))
    recs[0][output_name("fo-aic", "track_rms_N")] = math.nan
    v = M.fig3_tracking_claim(recs)
    assert v.n_unmeasured == 2 and v.verdict == "holds"  # that setting in both readings


def test_fig3_tracking_claim_is_declared_with_its_reading():
    names = CLAIM_UNKNOWNS[M.K_FIG3_TRACK]
    assert names[0] == "fig3_comparison" and set(names) >= {"inner_bandwidth", "adaptive_law", "fo_realisation",
                                                             "io_realisation"}
    assert UNKNOWNS["fig3_comparison"].values == ("orders", "io_aic")


def test_aic_unknowns_reproduces_the_fig3_scenario():
    """One point of the analysis is the Fig. 3 run the simulation section makes (overshoot and tracking RMS)."""
    from foanalysis.paper.simulation import fig3_scenario
    from foanalysis.paper.simulation.metrics import window_stats
    from foanalysis.paper.space_analysis import _aic_compute

    c = {"inner_bandwidth": np.array([600.0, 600.0]), "eq11": np.zeros(2), "sigma": np.full(2, 0.05),
         "alpha": np.array([1.1, 1.9])}
    out = _aic_compute({"fo_realisation": "gl", "io_realisation": "zoh", "environment": "paper", "force": "sine",
                        "t_end": 2.0, "io_twin": "yes"}, c)
    ref = fig3_scenario(orders=(1.1, 1.9), t_end=2.0)["sine"]
    rms = window_stats(ref.t, ref.force, ref.f_d, (P.FIG3_TRACKING_S[0], 2.0))["rms_N"]
    np.testing.assert_allclose(out[output_name("fo-aic", "track_rms_N")], rms[:2], rtol=1e-12)
    np.testing.assert_allclose(out[output_name("io-aic", "track_rms_N")], [rms[2]] * 2, rtol=1e-12)
    np.testing.assert_allclose(out[output_name("fo-aic", "overshoot_N")], ref.metrics["overshoot_N"][:2], rtol=1e-12)
    # without the twin its outputs stay NaN
    solo = _aic_compute({"fo_realisation": "gl", "io_realisation": "zoh", "environment": "paper", "force": "sine",
                         "t_end": 2.0, "io_twin": "no"}, c)
    assert np.isnan(solo[output_name("io-aic", "track_rms_N")]).all()
    np.testing.assert_allclose(solo[output_name("fo-aic", "track_rms_N")], rms[:2], rtol=1e-12)


# ------------------------------------------------------------------ sigma bound on the simulated loop
def _bound_recs(edge_of):
    """Unstable from the grid sigma edge_of(fo, w) on (None: stable everywhere)."""
    out = []
    for fo in ("gl", "oustaloup"):
        for w in (150.0, 600.0):
            e = edge_of(fo, w)
            for s in M.BOUND_SIGMAS:
                out.append({"fo_realisation": fo, "inner_bandwidth": w, "sigma": s,
                            "fo_aic_unstable": float(e is not None and s >= e)})
    return out


def test_bounds_gl_holds_when_the_loop_loses_stability_just_above_the_bound():
    v, edges = M.bounds_gl_claim(_bound_recs(lambda fo, w: 0.19), 0.19)
    # eq. 7 holds (first unstable at the bound itself), eq. 11's edge 0.19 / 0.21 is far above: inconclusive by the law
    assert v.verdict == "inconclusive" and v.region.startswith("holds for adaptive law = eq7; not for eq11")
    assert v.margin == pytest.approx(0.1) and not v.near_edge
    assert edges[("gl", 150.0, "eq11")] == (pytest.approx(0.19 / EQ11_FACTOR), pytest.approx(0.17 / EQ11_FACTOR))
    # a bound on the sigma of eq. 11 (its rate is sigma x 0.21: 0.19 / 0.21) holds under eq. 11 alone
    v, _ = M.bounds_gl_claim(_bound_recs(lambda fo, w: 0.19), 0.19 / EQ11_FACTOR)
    assert v.region.startswith("holds for adaptive law = eq11; not for eq7")


def test_bounds_gl_does_not_hold_when_the_loop_tolerates_several_times_the_bound():
    v, _ = M.bounds_gl_claim(_bound_recs(lambda fo, w: 0.9 if w > 300 else 0.5), 0.19)
    assert v.verdict == "does not hold" and v.n_settings == 2 * 2 * 2
    assert v.margin == pytest.approx(0.1 - (1 - 0.19 / 0.5))  # the closest: 0.5 at 150 rad/s under eq. 7
    # a loop stable over the whole grid: the edge is taken as the grid's top, still does not hold
    v, edges = M.bounds_gl_claim(_bound_recs(lambda fo, w: None), 0.19)
    assert v.verdict == "does not hold" and edges[("gl", 600.0, "eq7")] == (None, 2.0)


def test_bounds_gl_inconclusive_by_bandwidth_and_near_the_edge():
    # at 150 rad/s the loop loses stability at 0.21 (0.19 / 0.21 = 0.905: 0.005 inside the 10 %)
    v, _ = M.bounds_gl_claim(_bound_recs(lambda fo, w: 0.21 if w < 300 else 0.9), 0.19)
    assert v.verdict == "inconclusive"
    assert v.region == "holds only where inner-loop bandwidth = 150 rad/s and adaptive law = eq7 (2 of the 2 settings there)"
    assert v.margin == pytest.approx(0.1 - (1 - 0.19 / 0.21)) and v.near_edge
    # unstable below the bound (the bound optimistic): not "holds"
    v, _ = M.bounds_gl_claim(_bound_recs(lambda fo, w: 0.17), 0.19)
    assert v.verdict == "does not hold"


# ------------------------------------------------------------------ landing
def _walks(pd_of, fo_of, fell=()):
    """pd_of / fo_of(model, soft, h, scale) -> (landing peak N, settle s or NaN)."""
    out = {}
    for model in ("planar", "3d"):
        for soft in (0.005, 0.02):
            for h in (0.05, 0.2):
                for ctrl, scales, f in (("pd", (0.5, 1.0), pd_of), ("fo", (1.0,), fo_of)):
                    for sc in scales:
                        peak, settle = f(model, soft, h, sc)
                        out[(ctrl, model, soft, h, sc)] = {
                            "landing_peak_N": peak, "landing_settle_time_s": settle,
                            "fell": float((ctrl, model, soft, h) in fell)}
    return out


def test_landing_holds_when_the_peaks_match_and_the_oscillation_outlasts_the_settling():
    v, counts = M.landing_claim(_walks(lambda *a: (400.0, math.nan), lambda *a: (380.0, math.nan)))
    assert v.verdict == "holds" and v.n_settings == 2 * 2 * 2 * 2
    assert v.margin == pytest.approx(1 - 20.0 / 40.0)  # 20 N apart against 40 N allowed; settling unmeasured
    assert counts == {"n": 16, "same_peak": 16, "persists": 16, "longest_settle_s": None}


def test_landing_does_not_hold_when_both_settle_quickly_as_in_the_default_run():
    v, counts = M.landing_claim(_walks(lambda *a: (477.0, 0.044), lambda *a: (435.0, 0.061)))
    assert v.verdict == "does not hold"
    # the peaks' part holds (margin 1 - 42 / 47.7), the settling's fails: 0.061 s against 1 s
    assert v.margin == pytest.approx(0.061 - 1.0)
    assert counts == {"n": 16, "same_peak": 16, "persists": 0, "longest_settle_s": 0.061}


def test_landing_inconclusive_by_drop_height_near_the_edge_and_fallen_walks_unmeasured():
    def fo(model, soft, h, sc):
        return (438.0 if h < 0.1 else 300.0), math.nan  # 38 N of 40 N allowed at 0.05 m, FO far lower at 0.2 m
    v, counts = M.landing_claim(_walks(lambda *a: (400.0, math.nan), fo, fell=(("fo", "3d", 0.02, 0.2),)))
    assert v.verdict == "inconclusive" and v.region.startswith("holds for drop height <= 0.05 m (fails at 0.2 m)")
    assert v.margin == pytest.approx(0.05) and v.near_edge
    assert v.n_unmeasured == 2 and counts["n"] == 14 and counts["same_peak"] == 8


def test_landing_claim_is_declared_over_the_drop_height():
    assert "drop_height" in CLAIM_UNKNOWNS[M.K_LANDING] and "gait_period" not in CLAIM_UNKNOWNS[M.K_LANDING]
    u = UNKNOWNS["drop_height"]
    assert u.default == 0.1 and u.unit == "m"


# ------------------------------------------------------------------ the cold report's helper process
def test_contact_plan_reads_the_studies_of_the_section_in_its_order():
    from foanalysis.report import unknowns_section as US

    plan = US._contact_plan()
    names = [US._contact_desc(*p[1:])["name"] for p in plan]
    combos = [f"{fo}-zoh-{{w}}-centroid" for fo in UNKNOWNS["fo_realisation"].values] + [
        "gl-gl-{w}-centroid", "gl-zoh-{w}-weighted", "gl-gl-{w}-weighted"]
    want = [f"unknowns-contact-{c.format(w=w)}" for c in combos for w in ("2-4", "8-10")]
    want += [f"unknowns-contact-gl-zoh-{w}-centroid" for w in ("2-4", "8-10")]
    want += [f"unknowns-contact-sigma-{c.format(w='2-4')}" for c in combos]
    want += [f"unknowns-contact-alpha-{fo}-zoh-2-4-centroid" for fo in UNKNOWNS["fo_realisation"].values]
    assert names == want
    # the sigma studies share their names with the 4 s and 10 s ones: their folders differ by the fingerprint
    from foanalysis.report.study_cache import _folder
    folders = [_folder(US._contact_desc(*p[1:]))[1] for p in plan]
    assert len(set(folders)) == len(folders)
    assert [p[0] for p in plan].count("S4") == len(combos)


def test_prefetch_computes_every_study_of_the_section_from_the_other_end(monkeypatch):
    from foanalysis.report import quadruped_studies, unknowns_section as US

    calls = []
    monkeypatch.setattr(US, "_contact", lambda fo, io, window, grid, run, dz, tag="": calls.append(
        ("contact", US._contact_desc(fo, io, window, grid, dz, tag)["name"], run)))
    monkeypatch.setattr(US, "_stability", lambda P, run: calls.append(("stability", run)))
    for name in ("landing_studies", "bound_studies", "fig3_studies"):
        monkeypatch.setattr(M, name, lambda run, name=name: calls.append((name, run)))
    monkeypatch.setattr(quadruped_studies, "unknowns_walks", lambda run: calls.append(("walks", run)))
    US.prefetch()
    # the section reads the contact studies first and these last: the helper starts with these
    assert calls[:5] == [("landing_studies", True), ("bound_studies", True), ("fig3_studies", True),
                         ("stability", True), ("walks", True)]
    plan = [US._contact_desc(*p[1:])["name"] for p in US._contact_plan()]
    assert [c[1] for c in calls[5:]] == plan[::-1] and all(c[2] for c in calls[5:])
