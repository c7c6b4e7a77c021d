"""The study analyses over your own FO system (``system``), the contact loop's margins and norms
(``margins``) and the quadruped (``quadruped``): each chunk equals the direct calls, and the
numbers meet oracles that are not the code (closed forms, mpmath quadrature)."""
import math

import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.studies import Study, open_results, run_study, summarize, system_parameters


def _run(tmp_path, desc, name="s"):
    r = run_study(desc, str(tmp_path / name), scheduler="serial", progress=False)
    assert r.complete, r.failed
    return open_results(str(tmp_path / name))


# ------------------------------------------------------------------ system
SYS = {"analysis": "system", "fixed": {"system": "{k}*exp(-{L}s)/(1.5s^{a} + 1)"},
       "grid": {"k": [0.5, 2.0], "a": [0.8, 1.2], "L": [0.0, 0.3]},
       "outputs": ["stable", "phase_margin_deg", "gain_margin", "delay_margin_s", "peak_sensitivity",
                   "peak_complementary_sensitivity", "bandwidth", "hinf_norm", "h2_norm", "invalid"]}


def test_system_template_parameters_are_its_placeholders():
    assert system_parameters("{k}*exp(-{L}s)/({m}s^{a} + {k})") == ["k", "L", "m", "a"]
    st = Study.from_dict(SYS)
    assert st.dims == ("k", "a", "L") and set(st.analysis_spec.params) == {"k", "a", "L"}


def test_system_chunk_equals_direct_margins(tmp_path):
    from foanalysis.analysis.margins import stability_margins

    ds = _run(tmp_path, SYS)
    for k in (0.5, 2.0):
        for a in (0.8, 1.2):
            for L in (0.0, 0.3):
                r = stability_margins(f"{k}*exp(-{L}s)/(1.5s^{a} + 1)")
                pt = ds.sel(k=k, a=a, L=L)
                assert float(pt["stable"]) == float(r.stable) and float(pt["invalid"]) == 0.0
                for out, attr in (("phase_margin_deg", "phase_margin_deg"), ("gain_margin", "gain_margin"),
                                  ("delay_margin_s", "delay_margin"), ("hinf_norm", "hinf_norm"),
                                  ("h2_norm", "h2_norm"), ("bandwidth", "bandwidth")):
                    want = getattr(r, attr)
                    got = float(pt[out])
                    if want is None and out in ("phase_margin_deg", "gain_margin", "delay_margin_s"):
                        want = math.inf if r.stable else None  # a stable loop's missing margin is infinite
                    assert (math.isnan(got) if want is None else got == want), (k, a, L, out, got, want)
    # a delay L only turns the loop's phase: the delay margin drops by exactly L, |G| (so H2) stays
    dm = ds["delay_margin_s"]
    ok = np.isfinite(dm.sel(L=0.0).values)
    np.testing.assert_allclose(dm.sel(L=0.3).values[ok], dm.sel(L=0.0).values[ok] - 0.3, rtol=1e-9)
    np.testing.assert_allclose(ds["h2_norm"].sel(L=0.3).values, ds["h2_norm"].sel(L=0.0).values, rtol=1e-9)


def test_system_norms_meet_closed_forms(tmp_path):
    """k/(s + 1): H-inf = k, H2 = k/sqrt(2); loop k/(s+1) never crosses -180 deg (gain margin
    infinite), and its phase margin is 180 - atan(sqrt(k^2 - 1)) for k > 1 (infinite for k < 1:
    no gain crossover)."""
    desc = {"analysis": "system", "fixed": {"system": "{k}/(s + 1)"}, "grid": {"k": [0.5, 2.0, 5.0]},
            "outputs": ["hinf_norm", "h2_norm", "gain_margin", "phase_margin_deg", "stable"]}
    ds = _run(tmp_path, desc)
    k = np.array([0.5, 2.0, 5.0])
    np.testing.assert_allclose(ds["hinf_norm"].values, k, rtol=1e-9)
    np.testing.assert_allclose(ds["h2_norm"].values, k / math.sqrt(2), rtol=1e-9)
    assert np.isposinf(ds["gain_margin"].values).all() and (ds["stable"].values == 1).all()
    assert np.isposinf(ds["phase_margin_deg"].values[0])  # |L| < 1 everywhere: no gain crossover
    s = summarize(str(tmp_path / "s"))
    assert s["metrics"]["gain_margin"]["inf"] == 3 and s["metrics"]["gain_margin"]["nan"] == 0
    np.testing.assert_allclose(ds["phase_margin_deg"].values[1:], 180 - np.degrees(np.arctan(np.sqrt(k[1:] ** 2 - 1))),
                               rtol=1e-9)


def test_template_legal_only_at_some_values_is_accepted(tmp_path):
    """1/(s^a - s) is no system at a = 1 (a zero divisor) but is one at a = 0.5, 0.9: the template is
    accepted and the points run; a point that overflows is flagged invalid, not a failed chunk."""
    desc = {"analysis": "system", "fixed": {"system": "1/(s^{a} - s)"}, "grid": {"a": [0.5, 1.0, 0.9]},
            "outputs": ["stable", "invalid"]}
    ds = _run(tmp_path, desc)
    assert ds["invalid"].values.tolist() == [0.0, 1.0, 0.0]  # at a = 1 the divisor s - s is zero
    tiny = {"analysis": "system", "fixed": {"system": "{k}s^{a}"}, "grid": {"k": [1e-8, 1.0], "a": [1e-8]},
            "outputs": ["hinf_norm", "invalid"]}
    ds = _run(tmp_path, tiny, "tiny")
    assert ds["invalid"].values.shape == (2, 1) and np.isfinite(ds["invalid"].values).all()


def test_system_point_without_a_legal_system_is_flagged_not_dropped(tmp_path):
    desc = {"analysis": "system", "fixed": {"system": "1/({c}s + {d})"}, "grid": {"c": [0.0, 1.0], "d": [0.0, 2.0]},
            "outputs": ["stable", "hinf_norm", "invalid"]}
    ds = _run(tmp_path, desc)
    assert ds["invalid"].values.tolist() == [[1.0, 0.0], [0.0, 0.0]]  # 1/(0s + 0) is no system
    assert np.isnan(ds["hinf_norm"].values[0, 0]) and ds["hinf_norm"].values[1, 1] == pytest.approx(0.5, rel=1e-9)
    s = summarize(str(tmp_path / "s"))
    assert s["points"] == s["completed"] == 4


@pytest.mark.parametrize("desc, match", [
    ({"analysis": "system"}, "needs system ="),
    ({"analysis": "system", "fixed": {"system": "1/(s + 1)"}}, "has no {name} placeholder"),
    ({"analysis": "system", "fixed": {"system": "1/({a}s + "}}, "with every placeholder = 1: cannot parse"),
    ({"analysis": "system", "fixed": {"system": "{k}/(s + {p})"}, "grid": {"k": [1.0]}}, "p has no default"),
    ({"analysis": "system", "fixed": {"system": "{k}/(s + 1)"}, "grid": {"q": [1.0]}},
     "q is not a parameter of the system analysis; known: k, system"),
    ({"analysis": "system", "fixed": {"system": "{sample}/(s + {stable})"}}, r"placeholder \{sample\} is a name"),
    ({"analysis": "system", "fixed": {"system": "{k}/(s + {chunk})"}}, r"placeholder \{chunk\} is a name"),
    ({"analysis": "quadruped", "fixed": {"controller": "fo"}, "grid": {"pd_gain_scale": [0.5, 1.0]}},
     "pd_gain_scale is not a parameter of the quadruped analysis"),
    ({"analysis": "quadruped", "fixed": {"controller": "pd"}, "grid": {"alpha": [1.5]}},
     "alpha is not a parameter of the quadruped analysis"),
    ({"analysis": "quadruped", "fixed": {"t_end": 3.0}, "grid": {"period": [0.5, 1.5]}},
     r"t_end must be at least 1 \+ 2 period = 4 s for period = 1.5 s"),
])
def test_system_bad_descriptions(desc, match):
    with pytest.raises(ParameterError, match=match):
        Study.from_dict(desc)


# ------------------------------------------------------------------ margins of the contact loop
def test_margins_h2_of_the_contact_loop_meets_closed_form_and_mpmath(tmp_path):
    """alpha = 2: T = k/(m s^2 + b s + k), H2^2 = k / (2 b) (second-order closed form); alpha = 1.3
    against an mpmath quadrature of |T(jw)|^2 at 30 digits."""
    import mpmath as mp

    desc = {"analysis": "margins", "grid": {"alpha": [1.3, 2.0]}, "fixed": {"k_e": 2e4, "m_d": 0.8, "b_d": 60.0},
            "outputs": ["h2_closed_loop", "delay_margin_s", "stable"]}
    ds = _run(tmp_path, desc)
    h2 = ds["h2_closed_loop"].values
    assert h2[1] == pytest.approx(math.sqrt(2e4 / (2 * 60.0)), rel=1e-8)
    mp.mp.dps = 30
    a = mp.mpf("1.3")

    def t2(w):
        return abs(2e4 / (mp.mpf("0.8") * (1j * w) ** a + 60 * (1j * w) + 2e4)) ** 2

    want = mp.sqrt(mp.quad(t2, [0, 1, 10, 100, 1e3, 1e4, 1e5, mp.inf]) / mp.pi)
    assert h2[0] == pytest.approx(float(want), rel=1e-8)
    assert (ds["stable"].values == 1).all() and (ds["delay_margin_s"].values > 0).all()
    # alpha = 2: |L(jw)| = k / (w sqrt(m^2 w^2 + b^2)) = 1 at w_c^2 = (sqrt(b^4 + 4 m^2 k^2) - b^2) / (2 m^2),
    # phase margin pi/2 - atan(m w_c / b), delay margin = phase margin / w_c
    m, b, k = 0.8, 60.0, 2e4
    wc = math.sqrt((math.sqrt(b**4 + 4 * m**2 * k**2) - b**2) / (2 * m**2))
    assert ds["delay_margin_s"].values[1] == pytest.approx((math.pi / 2 - math.atan(m * wc / b)) / wc, rel=1e-9)


# ------------------------------------------------------------------ quadruped
def test_quadruped_chunk_equals_direct_runs(tmp_path):
    from foanalysis.paper.quadruped.gait import TrotGait
    from foanalysis.paper.quadruped.run import run_quadruped

    desc = {"analysis": "quadruped", "fixed": {"t_end": 2.0, "controller": "fo"},
            "grid": {"alpha": [1.5, 1.9], "period": [0.5]},
            "outputs": ["mean_stance_peak", "peak_force", "weight_balance", "fell", "tracking_rms"]}
    ds = _run(tmp_path, desc)
    for a in (1.5, 1.9):
        m = run_quadruped("fo", t_end=2.0, gait=TrotGait(period=0.5),
                          fo_params={"alpha": a, "m_d": 1.0, "b_d": 50.0, "k_d": 1000.0}).metrics
        pt = ds.sel(alpha=a, period=0.5)
        for k in ("mean_stance_peak", "peak_force", "weight_balance", "tracking_rms"):
            assert float(pt[k]) == m[k], (a, k)
        assert float(pt["fell"]) == float(m["fell"])


def test_quadruped_pd_gain_scale_and_bad_input(tmp_path):
    from foanalysis.paper.quadruped.controllers import PD_KD, PD_KP
    from foanalysis.paper.quadruped.run import run_quadruped

    desc = {"analysis": "quadruped", "fixed": {"t_end": 2.0, "controller": "pd"}, "grid": {"pd_gain_scale": [0.5]},
            "outputs": ["tracking_rms"]}
    ds = _run(tmp_path, desc)
    m = run_quadruped("pd", t_end=2.0, pd_gains=(0.5 * PD_KP, 0.5 * PD_KD)).metrics
    assert float(ds["tracking_rms"].values[0]) == m["tracking_rms"]
    with pytest.raises(ParameterError, match=r"solref_timeconst must be in \[0.002, 1\], got 0.001"):
        Study.from_dict({"analysis": "quadruped", "grid": {"solref_timeconst": [0.001]}})
    with pytest.raises(ParameterError, match=r"t_end must be in \[2, 60\]"):
        Study.from_dict({"analysis": "quadruped", "fixed": {"t_end": 1.0}})


def test_system_and_margins_on_dask_equal_serial(tmp_path):
    """The per-point analyses travel to Dask workers (template option included) and give the
    serial numbers, whatever the chunking."""
    from distributed import Client, LocalCluster

    desc = {**SYS, "chunk_points": 3}
    ref = _run(tmp_path, SYS, "ref")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        r = run_study(desc, str(tmp_path / "d"), client=client, progress=False)
        assert r.complete and r.chunks == 4  # (2, 2, 2) points in chunks of (1, 1, 2): trailing dims first
        ds = open_results(str(tmp_path / "d"))
        for o in SYS["outputs"]:
            np.testing.assert_array_equal(ds[o].values, ref[o].values)


def test_resume_refuses_a_reordered_grid_or_sample(tmp_path):
    """The fingerprint hashes sorted keys; the record's dims and sample order catch a reordered
    [grid] (a transposed shape) or [sample] (draws given to other parameters)."""
    from foanalysis.studies import StudyError

    base = {"analysis": "stability", "grid": {"alpha": [1.2, 1.5], "sigma": [0.01, 0.1, 0.5]}}
    run_study(base, str(tmp_path / "g"), scheduler="serial", progress=False)
    swapped = {"analysis": "stability", "grid": {"sigma": [0.01, 0.1, 0.5], "alpha": [1.2, 1.5]}}
    with pytest.raises(StudyError, match=r"dims \['alpha', 'sigma'\], not \['sigma', 'alpha'\]"):
        run_study(swapped, str(tmp_path / "g"), scheduler="serial", progress=False)
    samp = {"analysis": "stability", "grid": {"alpha": [1.3]}, "samples": 3, "seed": 1,
            "sample": {"m_d": {"dist": "uniform", "low": 0.5, "high": 1.0},
                       "b_d": {"dist": "uniform", "low": 40.0, "high": 60.0}}}
    run_study(samp, str(tmp_path / "s"), scheduler="serial", progress=False)
    other = {**samp, "sample": dict(reversed(list(samp["sample"].items())))}
    with pytest.raises(StudyError, match="sample_order"):
        run_study(other, str(tmp_path / "s"), scheduler="serial", progress=False)


def test_show_without_a_stable_output_maps_the_first_output(tmp_path, capsys):
    from foanalysis.cli import main

    desc = tmp_path / "m.toml"
    desc.write_text('analysis = "margins"\noutputs = ["phase_margin_deg"]\n[grid]\nalpha = [1.3, 1.7]\n'
                    'k_e = [2e3, 5e4]\n')
    assert main(["study", "run", str(desc), "--out", str(tmp_path / "o"), "--scheduler", "serial"]) == 0
    capsys.readouterr()
    assert main(["study", "show", str(tmp_path / "o")]) == 0
    assert (tmp_path / "o" / "figures" / "map_phase_margin_deg_alpha_k_e_mean.png").exists()


def test_margins_skips_the_closed_loop_h2_nobody_asked_for(tmp_path, monkeypatch):
    from foanalysis.analysis import norms

    def boom(g):
        raise AssertionError("h2_norm called although h2_closed_loop is not an output")

    monkeypatch.setattr(norms, "h2_norm", boom)
    ds = _run(tmp_path, {"analysis": "margins", "grid": {"alpha": [1.3]}, "outputs": ["phase_margin_deg"]})
    assert np.isfinite(ds["phase_margin_deg"].values).all()
    with pytest.raises(AssertionError):  # and it is called when asked (the patch is in effect)
        from foanalysis.studies import compute_chunk

        compute_chunk("margins", {}, {"alpha": np.array([1.3]), "m_d": np.array([1.0]), "b_d": np.array([44.0]),
                                      "k_e": np.array([8e3])}, ["h2_closed_loop"])
