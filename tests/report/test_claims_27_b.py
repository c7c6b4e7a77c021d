"""Verdict functions over the unknowns added in issue 27 (order, update rate, Fig. 9 run and defuzzification,
the shared quadruped walks), each on planted evidence giving each of the three verdicts."""
import math

import numpy as np

import pytest

from foanalysis.paper.space_analysis import output_name
from foanalysis.report import space_claims as SC
from foanalysis.report import further_claims as F


def _rec(over, fo="gl", io="gl", w=600.0, law=0.0, dz="centroid", k_d=484.0, sigma=0.05, **extra):
    r = {"fo_realisation": fo, "io_realisation": io, "inner_bandwidth": w, "eq11": law, "defuzzification": dz,
         "k_d": k_d, "sigma": sigma, **extra}
    for c, v in over.items():
        r[output_name(c, "overshoot_N")] = v
    return r


def _order_recs(gap_of):
    """FO-AIC 2 N, Fuzzy-FO-AIC 1.5 N; their alpha = 2 twins above them by gap_of(w) (plus the tolerance)."""
    out = []
    for w in (150.0, 600.0):
        for law in (0.0, 1.0):
            g = gap_of(w)
            out.append(_rec({"fo-aic": 2.0, "fuzzy-fo-aic": 1.5, "io-aic": 2.0 + 3.0 + g, "fuzzy-io-aic": 1.5 + 1.0 + g},
                            w=w, law=law))
    # a record of another realisation is never read: the order is isolated by the GL scheme only
    out.append(_rec({"fo-aic": 99.0, "fuzzy-fo-aic": 99.0, "io-aic": 0.0, "fuzzy-io-aic": 0.0}, fo="eq10", io="zoh"))
    return out


@pytest.mark.parametrize("gap_of, verdict, region", [
    (lambda w: 5.0, "holds", None),
    (lambda w: -1.0, "does not hold", None),
    (lambda w: 5.0 if w > 300 else -1.0, "inconclusive", "holds for inner-loop bandwidth >= 600 rad/s"),
])
def test_order_claim_three_verdicts(gap_of, verdict, region):
    v = SC.order_claim(_order_recs(gap_of))
    assert v.verdict == verdict and v.n_settings == 4
    if region:
        assert v.region.startswith(region)
    # the margin is the smaller excess over the tolerance, in N
    assert v.margin == pytest.approx(min(gap_of(150.0), gap_of(600.0)) if verdict != "inconclusive" else 5.0)


def _rate_recs(seq_of):
    """Overshoots over sigma for every adaptive row, at two bandwidths, both realisations paired."""
    sig = (0.01, 0.03, 0.05)
    out = []
    for w in (200.0, 600.0):
        for fo, io in (("gl", "zoh"), ("gl", "gl"), ("eq10", "zoh")):
            for i, s in enumerate(sig):
                out.append(_rec({c: seq_of(w, c)[i] for c in SC.ADAPTIVE}, fo=fo, io=io, w=w, sigma=s))
    return out


@pytest.mark.parametrize("seq_of, verdict", [
    (lambda w, c: (1.0, 1.5, 2.0), "holds"),  # rises by 1 N > 0.5 N, monotone
    (lambda w, c: (2.0, 1.5, 1.0), "does not hold"),  # falls
    (lambda w, c: (1.0, 1.5, 2.0) if w > 300 else (1.0, 1.1, 1.2), "inconclusive"),  # too small a rise at 200 rad/s
])
def test_rate_overshoot_claim_three_verdicts(seq_of, verdict):
    v = SC.rate_overshoot_claim(_rate_recs(seq_of))
    assert v.verdict == verdict
    # gl/eq10 FO rows x zoh/gl IO rows at each bandwidth: 3 pairings (eq10 has no GL IO rows of its own)
    assert v.n_settings == 2 * 4
    if verdict == "inconclusive":
        assert "inner-loop bandwidth >= 600 rad/s" in v.region
    if verdict == "holds":
        assert v.margin == pytest.approx(0.5)


def test_rate_overshoot_claim_margin_sees_a_fall_within_a_rise():
    # rises 1.5 N overall but falls 0.2 N on the way (more than the 0.05 N noise): fails, negative margin
    v = SC.rate_overshoot_claim(_rate_recs(lambda w, c: (1.0, 0.8, 2.5)))
    assert v.verdict == "does not hold" and v.margin == pytest.approx(-0.15)


def _fig9(settle_fo, p2p, k_high, dz="centroid", run9="split", sigma=0.05):
    r = {"k_high": k_high, "defuzzification": dz, "fig9_run": run9, "sigma": sigma}
    for c in ("io-ic", "fuzzy-io-aic", "fo-ic", "fuzzy-fo-aic"):
        r[output_name(c, "settle_s")] = settle_fo if c.startswith(("fo", "fuzzy-fo")) else 1.0
        r[output_name(c, "p2p_ramp_N")] = p2p[c]
        r[output_name(c, "p2p_resid_N")] = 0.5 * p2p[c]
    return r


_OSC = {"io-ic": 2.0, "fuzzy-io-aic": 10.0, "fo-ic": 0.3, "fuzzy-fo-aic": 0.2}  # the paper's picture
_FLAT = {"io-ic": 0.1, "fuzzy-io-aic": 0.1, "fo-ic": 0.3, "fuzzy-fo-aic": 0.2}  # no IO oscillation


def _contact_claims(step, ramp):
    return SC.fig9_claims((step, ramp))


@pytest.mark.parametrize("single_ok, verdict", [(True, "holds"), (None, "does not hold"), (False, "inconclusive")])
def test_fig9_claims_over_run_and_defuzzification(single_ok, verdict):
    step, ramp = [], []
    for k in (12000.0, 20000.0):
        for dz in ("centroid", "weighted"):
            for run9 in ("split", "single"):
                ok = single_ok if run9 == "single" else (single_ok is not None)
                step.append(_fig9(0.1 if ok else 5.0, _OSC, k, dz, run9))
                ramp.append(_fig9(0.1, _OSC if ok else _FLAT, k, dz, run9))
    out = _contact_claims(step, ramp)
    for key in (SC.K_FIG9_STEP, SC.K_FIG9_RAMP):
        v = out[key]
        assert v.verdict == verdict and v.n_settings == 8, key
        assert {tuple(sorted(r["setting"])) for r in v.rows} == {("defuzzification", "fig9_run", "k_high")}
        if verdict == "inconclusive":
            assert v.region == "holds for Fig. 9 run = split; not for single"
    # IO-IC has no fuzzy schedule: its claim is read once per (k_high, run)
    assert out[SC.K_FIG9_MINOR].n_settings == 4


@pytest.mark.parametrize("lo_p2p, verdict", [(5.0, "holds"), (20.0, "does not hold"), (None, "inconclusive")])
def test_update_rate_suppression_over_run_and_defuzzification(lo_p2p, verdict):
    by = {}
    for dz in ("centroid", "weighted"):
        for run9 in ("split", "single"):
            p_lo = lo_p2p if lo_p2p is not None else (5.0 if dz == "centroid" else 20.0)
            by[(20000.0, dz, run9)] = [_fig9(0.1, dict(_OSC, **{"fuzzy-io-aic": p_lo}), 20000.0, dz, run9, 0.01),
                                       _fig9(0.1, _OSC, 20000.0, dz, run9, 0.05)]
    claim, v = F.update_rate_suppression(by, SC.value)
    assert v.verdict == verdict == claim["verdict"] and v.n_settings == 4
    if verdict == "inconclusive":
        assert v.region == "holds for defuzzification = centroid; not for weighted"


def _walk(peak, fell=0.0):
    return {"peak_force": peak + 5.0, "mean_stance_peak": peak, "weight_balance": 1.0, "contacts_per_stance": 1.0,
            "tracking_rms": 0.004, "fell": fell, "knee_torque_rate_rms": 10.0}


def test_sensitivity_rows_come_from_the_shared_walks(monkeypatch):
    from foanalysis.paper.quadruped.study import DEFAULT_SETTINGS, SETTING_DEFAULTS
    from foanalysis.report import quadruped_studies as Q

    asked = []

    def fake_study(name, ctrl, model, grid, run):
        asked.append((name, ctrl, model, tuple(grid)))
        (p, vals), = grid.items()
        return [dict(_walk(40.0 + v), **{p: v}) for v in vals]

    walks = {}
    for ctrl in ("pd", "fo"):
        for soft in (0.004, 0.005, 0.01, 0.02):
            for period in (0.4, 0.5, 0.6):
                for scale in ((0.5, 1.0) if ctrl == "pd" else (1.0,)):
                    base = 60.0 if ctrl == "pd" else 50.0
                    walks[(ctrl, "planar", soft, period, scale)] = _walk(base + 100 * soft + scale,
                                                                         1.0 if period == 0.4 else 0.0)
    monkeypatch.setattr(Q, "_study", fake_study)
    monkeypatch.setattr(Q, "unknowns_walks", lambda run=True: walks)
    st = Q.sensitivity_from_studies(run=False, matched=False)
    assert len(st.rows) == sum(len(v) for _, _, v in DEFAULT_SETTINGS)
    # only the values the shared planar walks do not hold are studies of their own; the default never
    assert sorted(a[0] for a in asked) == ["sensitivity-quadruped-fo-alpha", "sensitivity-quadruped-fo-b_d",
                                           "sensitivity-quadruped-fo-m_d", "sensitivity-quadruped-pd-pd_gain_scale"]
    by = {(r["parameter"], r["value"]): r for r in st.rows}
    assert by[("solref_timeconst", 0.01)]["pd"]["mean_stance_peak"] == pytest.approx(60.0 + 1.0 + 1.0)
    assert by[("period", 0.4)]["fo_below_pd"] is None and by[("period", 0.4)]["fo"]["fell"] is True  # a fall
    assert by[("pd_gain_scale", 2.0)]["pd"]["mean_stance_peak"] == pytest.approx(42.0)
    assert by[("alpha", 1.9)]["fo"]["mean_stance_peak"] == pytest.approx(41.9)
    d = SETTING_DEFAULTS
    for p in ("alpha", "m_d", "b_d", "pd_gain_scale"):  # the default setting is the one planar walk
        assert by[(p, d[p])]["pd"] == by[("period", d["period"])]["pd"]
    assert all(isinstance(r["fo"]["fell"], bool) for r in st.rows)
    assert not math.isnan(st.fo_below_pd_fraction)


def test_sensitivity_caption_lists_the_settings_of_the_rows():
    from foanalysis.paper.quadruped.study import QuadrupedStudy
    from foanalysis.report.quadruped_section import sensitivity_caption

    def row(p, v, pd, fo):
        return {"group": p, "parameter": p, "value": v, "pd": {"mean_stance_peak": pd, "peak_force": pd + 1},
                "fo": {"mean_stance_peak": fo, "peak_force": fo + 1}, "fo_below_pd": fo < pd}

    st = QuadrupedStudy([row("period", 0.4, 71.0, 60.0), row("period", 0.5, 46.0, 48.0), row("alpha", 1.7, 46.0, 48.0),
                         row("alpha", 1.9, 46.0, 80.0)])
    cap = sensitivity_caption(st)
    assert "FO's mean stance peak is below PD's at period = 0.4;" in cap
    assert "PD's is within 65-75 N at period = 0.4;" in cap
    assert "FO's largest peak is below 50 N at period = 0.5" in cap and "alpha = 1.7" not in cap  # the default once


def test_fig11_caption_is_the_drawn_runs():
    import re

    from foanalysis.paper.quadruped.run import run_quadruped
    from foanalysis.plotting.quadruped import plot_quadruped_forces
    from foanalysis.report.quadruped_section import fig11_caption

    runs = {c: run_quadruped(c, t_end=2.5) for c in ("pd", "fo")}
    m = {c: r.as_dict()["metrics"] for c, r in runs.items()}
    cap = fig11_caption(m)
    fig = plot_quadruped_forces([runs["pd"], runs["fo"]])
    for ax, c, label in zip(fig.axes, ("pd", "fo"), ("PD", "FO")):
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        legs = [lines[k] for k in ("FL", "FR", "RL", "RR")]
        t = legs[0].get_xdata()
        f = np.array([ln.get_ydata() for ln in legs])
        walk_from = float(re.search(r"walking peaks from ([\d.]+) s on", cap).group(1))
        landing = float(re.search((r"PD peak" if c == "pd" else r"FO [\d.]+ s,") + r" ([\d.]+) N", cap).group(1))
        assert landing == pytest.approx(f[:, t < walk_from].max(), rel=0.01)
        largest = float(re.search(r"largest: PD ([\d.]+) N, FO ([\d.]+) N", cap).group(1 if c == "pd" else 2))
        (dashed,) = [ln for k, ln in lines.items() if k.startswith("walking peak")]
        assert largest == pytest.approx(dashed.get_ydata()[0], rel=0.01)
        assert largest == pytest.approx(f[:, t >= walk_from].max(), rel=0.01)
        assert ax.get_ylabel() == "foot contact force [N]"


def test_sensitivity_figure_draws_the_rows_and_keeps_its_legend_off_the_panels():
    from foanalysis.paper.quadruped.study import QuadrupedStudy
    from foanalysis.plotting.quadruped import plot_quadruped_study

    def row(g, p, v, pd, fo):
        return {"group": g, "parameter": p, "value": v, "pd": {"mean_stance_peak": pd, "peak_force": pd + 10},
                "fo": {"mean_stance_peak": fo, "peak_force": fo + 30}, "fo_below_pd": fo < pd}

    st = QuadrupedStudy([row("contact softness", "solref_timeconst", 0.004, 60.0, 76.0),
                         row("contact softness", "solref_timeconst", 0.005, 46.0, 60.0),
                         row("FO b_d", "b_d", 25.0, 46.0, 87.0), row("FO b_d", "b_d", 50.0, 46.0, 60.0)])
    fig = plot_quadruped_study(st)
    ax = fig.axes[0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert list(lines["FO largest peak"].get_ydata()) == [106.0, 90.0]
    assert list(lines["PD mean stance peak"].get_ydata()) == [60.0, 46.0]
    assert ax.get_legend() is None and len(fig.legends) == 1  # one figure legend, outside the panels
    assert min(t.get_fontsize() for t in fig.legends[0].get_texts()) >= 9
    assert "[s]" in ax.get_xlabel() and "[N s/m]" in fig.axes[1].get_xlabel() and "[N]" in ax.get_ylabel()


@pytest.mark.parametrize("seq_of, verdict, region", [
    (lambda fo, w: (1.0, 2.0, 4.0), "holds", None),
    (lambda fo, w: (4.0, 2.0, 1.0), "does not hold", None),
    (lambda fo, w: (1.0, 2.0, 4.0) if fo != "eq10" else (2.0, 1.9, 4.0), "inconclusive",
     "holds for FO realisation = gl, oustaloup; not for eq10"),
])
def test_fig3_order_claim_three_verdicts(seq_of, verdict, region):
    recs = []
    for fo in ("gl", "oustaloup", "eq10"):
        for w in (200.0, 600.0):
            for law in (0.0, 1.0):
                for a, o in zip((1.1, 1.5, 1.9), seq_of(fo, w)):
                    recs.append(_rec({"fo-aic": o}, fo=fo, io="zoh", w=w, law=law, alpha=a))
    v = SC.fig3_order_claim(recs)
    # the eq. 10 filter runs eq. 11 whatever the flag: its two law settings are one
    assert v.verdict == verdict and v.n_settings == 2 * 2 + 2 * 2 + 2
    assert v.region == region
    if verdict == "holds":
        assert v.margin == pytest.approx(1.0)


def test_sweep_caption_on_a_planted_sweep_names_every_kind_of_run():
    import matplotlib

    matplotlib.use("Agg")
    from foanalysis.paper.claims import fmt
    from foanalysis.paper.simulation.sweep import SweepResult
    from foanalysis.plotting.simulation import plot_sweep
    from foanalysis.report.sweep_captions import sweep_caption, sweep_facts

    v = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    ideal = {"stable": np.array([1, 1, 1, 0, 0], bool), "growth_rate": np.array([-5.0, -2.0, -0.01, 1.0, np.nan]),
             "diverged": np.array([0, 0, 0, 0, 1], bool), "contact_lost": np.array([0, 0, 1, 1, 1], bool),
             "oscillating": np.zeros(5, bool), "first_unstable": 0.3, "last_stable": 0.2}
    full = {"stable": np.array([1, 1, 1, 0, 0], bool), "growth_rate": np.array([-5.0, 0.01, 0.02, np.nan, np.nan]),
            "diverged": np.zeros(5, bool), "contact_lost": np.array([0, 0, 0, 1, 1], bool),
            "oscillating": np.array([0, 1, 1, 0, 0], bool), "first_unstable": 0.3, "last_stable": 0.2}
    sw = SweepResult("sigma", v, {}, {"ideal": ideal, "full": full},
                     {"growth_rate": np.array([-4.0, -2.2, -0.02, 1.1, 2.0]), "exact": 0.25, "printed": 0.04,
                      "derived": 0.26})
    f = sweep_facts(sw)
    assert f["modes"]["ideal"]["lost_counted_stable"] == [0.2] and f["modes"]["full"]["oscillating_counted_stable"] == [0.1, 0.2]
    assert f["modes"]["full"]["first_flat"] == 0.1 and f["modes"]["full"]["first_lost"] == 0.3
    cap = sweep_caption(sw, "head", fmt)
    assert "stable up to sigma = 0.2 and lose stability from 0.3" in cap
    assert "at sigma = 0.2 their force falls to zero although they count as stable" in cap
    assert "loses contact from sigma = 0.3 (stable up to 0.2)" in cap
    assert "at sigma = 0.1-0.2 its runs count as stable but hold a sustained oscillation (squares)" in cap
    assert "within 9.1 % at the median and 25 % at worst (sigma = 0)" in cap  # |1 - 5/4|, |1 - 2/2.2|, |1 - 1/1.1|
    ax = plot_sweep(sw).axes[0]
    labels = {ln.get_label(): list(ln.get_xdata()) for ln in ax.get_lines()}
    assert labels["counted stable, sustained oscillation (full)"] == [0.1, 0.2]
    assert labels["counted stable, force fell to zero (ideal: bilateral spring)"] == [0.2]
    assert labels["unstable: contact lost or growing (ideal)"] == [0.3]


def test_section_cache_reads_what_the_same_code_built_and_rebuilds_on_a_change(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from foanalysis.report import section_cache as C
    from foanalysis.report.section import ReportContext, Section

    monkeypatch.setenv("FOANALYSIS_REPORT_CACHE", str(tmp_path / "cache"))
    calls = []

    def build(ctx):
        calls.append(1)
        fig = Figure()
        fig.add_subplot().plot([0, 1], [len(calls), 2])
        rel = ctx.figure(fig, "demo", svg=True)
        return Section("demo", "Demo", f"![x]({rel})", {"n": len(calls)}, [], [])

    def run(folder):
        ctx = ReportContext(folder=str(folder), quick=False, progress=lambda m: None)
        return C.cached_section("demo_section", ctx, build)

    first = run(tmp_path / "a")
    second = run(tmp_path / "b")
    assert len(calls) == 1 and second.numbers == first.numbers == {"n": 1}  # read, not built again
    for f in ("figures/demo.png", "figures/demo.svg"):  # the figure files come back with it
        assert (tmp_path / "b" / f).read_bytes() == (tmp_path / "a" / f).read_bytes()
    monkeypatch.setitem(C._KEY, "key", "0" * 16)  # other code: built again
    assert run(tmp_path / "c").numbers == {"n": 2} and len(calls) == 2
    # the key covers the package's files
    C._KEY.clear()
    k = C.code_key()
    assert len(k) == 16 and C.code_key() == k
