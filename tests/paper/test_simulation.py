"""Contact simulator of Sec. 4.1: filters against closed forms and independent recursions, the
eq. 10 loop against the exact discrete stability model, steady states against eq. 4, metrics on
synthetic traces, bad input, the CLI and the figures."""
import json
import math
import warnings

import mpmath as mp
import numpy as np
import pytest

from foanalysis.errors import ParameterError, StabilityWarning
from foanalysis.paper.simulation import (
    CONTROLLER_NAMES,
    compare_controllers,
    force_metrics,
    kd_sweep,
    make_filter,
    simulate_contact,
)
from foanalysis.paper.simulation.environment import force_profile, stiffness_profile
from foanalysis.paper.simulation.impedance_filters import zoh_discretise


def _open_loop_step(kind, m, b, k, alpha, T, t_end, **kw):
    n = int(round(t_end / T))
    f = make_filter(kind, m, b, k, alpha, T, n, **kw)
    out = [f.output()[0]]
    for _ in range(n):
        f.update(np.ones(1))
        out.append(f.output()[0])
    return np.arange(n + 1) * T, np.array(out)


# ---------------------------------------------------------------- filters
def test_gl_alpha_2_and_1_are_the_backward_euler_io_recursions():
    T, n, m, b, k = 0.004, 300, 1.0, 44.0, 484.0
    u = np.sin(np.arange(n) * 0.05) + 1.0
    for alpha in (2.0, 1.0):
        f = make_filter("gl", m, b, k, alpha, T, n)
        e = [0.0, 0.0]  # e_{-1} = e_0 = 0
        got = [f.output()[0]]
        for i in range(n):
            f.update(u[i:i + 1])
            got.append(f.output()[0])
            if alpha == 2.0:  # m (e+ - 2e + e-)/T^2 + b (e+ - e)/T + k e+ = u
                nxt = (u[i] + m * (2 * e[-1] - e[-2]) / T**2 + b * e[-1] / T) / (m / T**2 + b / T + k)
            else:  # (m + b)(e+ - e)/T + k e+ = u
                nxt = (u[i] + (m + b) * e[-1] / T) / ((m + b) / T + k)
            e.append(nxt)
        np.testing.assert_allclose(got, e[1:], rtol=1e-12, atol=1e-15)


def _mittag_leffler(a, z):
    mp.mp.dps = 40
    return float(mp.nsum(lambda j: mp.mpf(z) ** j / mp.gamma(a * j + 1), [0, mp.inf]))


def test_gl_filter_step_response_against_mittag_leffler_first_order():
    # m D^a e + k e = 1 (b = 0): e = (1 - E_a(-(k/m) t^a)) / k
    a, times = 1.3, (0.5, 1.0, 2.0)
    exact = np.array([1.0 - _mittag_leffler(a, -t**a) for t in times])
    errs = []
    for T in (2e-3, 1e-3):
        t, e = _open_loop_step("gl", 1.0, 0.0, 1.0, a, T, 2.0)
        errs.append(np.abs(e[[int(round(tt / T)) for tt in times]] - exact))
    assert np.max(errs[1]) < 1e-3
    order = np.log2(errs[0] / errs[1])
    np.testing.assert_allclose(order, 1.0, atol=0.1)  # first order in T


def test_gl_short_memory_window_converges_to_full_memory():
    _, full = _open_loop_step("gl", 1.0, 44.0, 484.0, 1.3, 0.004, 2.0)
    errs = [np.max(np.abs(_open_loop_step("gl", 1.0, 44.0, 484.0, 1.3, 0.004, 2.0, memory=L)[1] - full))
            for L in (25, 100, 400)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-3 * np.max(np.abs(full))


def test_oustaloup_and_gl_realisations_agree():
    # two independent realisations of m_d s^1.3 + b_d s + k_d: fine-step GL against Oustaloup (ZOH)
    _, gl = _open_loop_step("gl", 1.0, 44.0, 484.0, 1.3, 2.5e-4, 3.0)
    _, ou = _open_loop_step("oustaloup", 1.0, 44.0, 484.0, 1.3, 1e-3, 3.0)
    assert np.max(np.abs(gl[::4] - ou)) < 2e-3 * np.max(np.abs(gl))


@pytest.mark.parametrize("beta", [0.3, 0.6])
def test_zoh_filters_against_closed_form_step_responses(beta):
    m, b, T = 1.0, 44.0, 0.004
    t, io = _open_loop_step("io", m, b, 0.0, 2.0, T, 1.0)
    ramp = lambda mm, bb, tt: tt / bb - mm / bb**2 * (1.0 - np.exp(-bb * tt / mm))  # m e'' + b e' = 1
    np.testing.assert_allclose(io, ramp(m, b, t), rtol=1e-9, atol=1e-14)
    _, e10 = _open_loop_step("eq10", m, b, 0.0, 1.0 + beta, T, 1.0)
    np.testing.assert_allclose(e10, ramp(m / beta, b / (beta * (1 - beta)), t), rtol=1e-9, atol=1e-14)
    _, e9 = _open_loop_step("beta_mapped", m, b, 0.0, 1.0 + beta, T, 1.0)
    np.testing.assert_allclose(e9, beta * ramp(m, b, t) + (1 - beta) * t / b, rtol=1e-9, atol=1e-14)


def test_zoh_discretise_matches_scalar_closed_form():
    a, T = -3.0, 0.1
    Phi, Gam = zoh_discretise(np.array([[[a]]]), np.array([[2.0]]), T)
    assert Phi[0, 0, 0] == pytest.approx(math.exp(a * T), rel=1e-13)
    assert Gam[0, 0] == pytest.approx(2.0 * (math.exp(a * T) - 1) / a, rel=1e-13)


# ---------------------------------------------------------------- loop against the stability model
def _eq10_recursion(sigma, beta, T, m_d, b_d, k_e, F_d, n):
    """Independent scalar recursion of the exact ZOH eq. 10 filter with law 11 and f_e = -k_e e."""
    M, B = m_d / beta, b_d / (beta * (1 - beta))
    a = B / M
    q = math.exp(-a * T)
    p11, p12, p22 = 1.0, (1 - q) / a, q
    g1, g2 = (T - (1 - q) / a) / (a * M), (1 - q) / (a * M)
    e = v = rho = 0.0
    c_prev = 0.0
    f = []
    for k in range(n + 1):
        fe = -k_e * e
        f.append(fe)
        if k:
            rho += sigma * beta * (1 - beta) * c_prev / b_d  # eq. 11 as printed
        u = (fe - F_d) - B * rho
        e, v = p11 * e + p12 * v + g1 * u, p22 * v + g2 * u
        c_prev = F_d - fe
    return np.array(f)


@pytest.mark.parametrize("sigma", [0.05, 0.12, 0.25])
def test_eq10_loop_reproduces_exact_discrete_model(sigma):
    n = 750
    res = simulate_contact("fo-aic", sigma, realisation="eq10", environment="constant", t_end=n * 0.004,
                           ideal_tracking=True, friction=False, unilateral=False)
    ref = _eq10_recursion(sigma, 0.3, 0.004, 1.0, 44.0, 8000.0, 30.0, n)
    # an unstable run is stopped once |x| > 1 m; compare every sample up to there
    upto = n + 1 if np.isnan(res.t_diverged[0]) else int(round(res.t_diverged[0] / 0.004)) + 1
    assert upto > 300
    np.testing.assert_allclose(res.force[0, :upto], ref[:upto], rtol=1e-9, atol=1e-9 * 30)


@pytest.mark.parametrize("sigma", [0.12, 0.2, 0.21])
def test_simulated_growth_rate_matches_spectral_radius(sigma):
    from foanalysis.paper import sampled_data as stability
    rho = stability.spectral_radius(sigma, 0.3, 0.004, 1.0, 44.0, 8000.0)
    res = simulate_contact("fo-aic", sigma, realisation="eq10", environment="constant", t_end=4.0,
                           ideal_tracking=True, friction=False, unilateral=False)
    d = np.abs(res.force[0] - 30.0)
    i1, i2 = int(2.0 / 0.004), int(4.0 / 0.004)
    measured = np.log(np.max(d[i2 - 250:i2 + 1]) / np.max(d[i1 - 250:i1 + 1])) / 2.0
    assert measured == pytest.approx(math.log(rho) / 0.004, rel=0.05)


# ---------------------------------------------------------------- steady states, limits
@pytest.mark.parametrize("controller, realisation", [("io-ic", "gl"), ("fo-ic", "gl"), ("fo-ic", "oustaloup"),
                                                     ("fo-ic", "beta_mapped")])
@pytest.mark.parametrize("k_d", [100.0, 2000.0])
def test_ic_steady_state_is_eq4(controller, realisation, k_d):
    # eq. 4 with ideal tracking and the reference on the surface: f_ss = k_e F_d / (k_e + k_d)
    res = simulate_contact(controller, 0.0, realisation=realisation, environment="constant", t_end=6.0,
                           k_d=k_d, ideal_tracking=True, friction=False)
    assert res.force[0, -1] == pytest.approx(8000.0 * 30.0 / (8000.0 + k_d), rel=1e-4)


@pytest.mark.parametrize("controller", ["io-aic", "fo-aic", "fuzzy-fo-aic"])
def test_adaptive_controllers_remove_the_steady_error(controller):
    res = simulate_contact(controller, 0.05, environment="constant", t_end=6.0, ideal_tracking=True, friction=False)
    assert abs(res.force[0, -1] - 30.0) < 1e-3


def test_full_loop_approaches_ideal_tracking_with_a_stiff_servo():
    from foanalysis.paper.simulation import InnerLoop

    ideal = simulate_contact("fo-aic", 0.05, environment="constant", t_end=1.0, ideal_tracking=True, friction=False)
    errs = []
    for kp, kv in ((3.6e5, 1200.0), (1e6, 2000.0)):
        r = simulate_contact("fo-aic", 0.05, environment="constant", t_end=1.0, friction=False,
                             inner=InnerLoop(kp=kp, kv=kv))
        errs.append(np.max(np.abs(r.force[0] - ideal.force[0])))
    assert errs[1] < errs[0] < 3.0


def test_batch_equals_separate_runs():
    sig = [0.0, 0.02, 0.05]
    batch = simulate_contact("fuzzy-fo-aic", sig, t_end=0.5)
    for i, s in enumerate(sig):
        one = simulate_contact("fuzzy-fo-aic", s, t_end=0.5)
        np.testing.assert_allclose(batch.force[i], one.force[0], rtol=1e-12, atol=1e-12)


def test_unilateral_contact_force_never_negative_and_divergence_is_clean():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        res = simulate_contact("fo-aic", [0.05, 3.0], realisation="eq10", t_end=3.0)
    assert np.all(res.force >= 0.0) and np.all(np.isfinite(res.force)) and np.all(np.isfinite(res.sigma))
    assert res.metrics["stable"][0] and not res.metrics["stable"][1]
    d = res.run_dict(1)
    assert np.all(np.isfinite(d["force"])) and len(d["t"]) == len(d["force"])


def test_stability_warning_above_the_exact_bound():
    from foanalysis.paper import sampled_data as stability
    crit = stability.critical_sigma(0.3, 0.004, 1.0, 44.0, 8000.0)
    with pytest.warns(StabilityWarning, match=rf"sigma=0.195 for fo-aic \(eq10\) is at or above the exact "
                                              rf"sampled-data bound {crit:.4g} .*corrected derivation 0.2009"):
        simulate_contact("fo-aic", 0.195, realisation="eq10", t_end=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", StabilityWarning)
        simulate_contact("fo-aic", 0.185, realisation="eq10", t_end=0.1)  # below the exact bound: silent
        simulate_contact("fo-aic", 0.3, realisation="gl", t_end=0.1)  # the eq. 10 bounds do not apply to GL


def test_compare_controllers_runs_the_six_in_one_batch():
    res = compare_controllers(t_end=0.5)
    assert res.controller == list(CONTROLLER_NAMES)
    assert np.all(res.sigma[[0, 3]] == 0.0)  # -ic controllers have no update rate
    assert np.all(res.sigma[[1, 4]][:, 1:] == 0.05)
    assert np.all((res.sigma[[2, 5]] >= 0.0) & (res.sigma[[2, 5]] <= 0.05))


def test_kd_sweep_steady_error_follows_eq4():
    # one batch: IO-IC and FO-IC for each k_d; eq. 4 gives the steady error k_d F_d / (k_d + k_e)
    res = kd_sweep((50.0, 484.0, 2000.0), t_end=6.0, environment="constant", ideal_tracking=True, friction=False)
    assert res.controller == ["io-ic"] * 3 + ["fo-ic"] * 3
    np.testing.assert_allclose(30.0 - res.force[:, -1], 30.0 * res.k_d / (res.k_d + 8000.0), rtol=1e-3)


# ---------------------------------------------------------------- environment and metrics
def test_profiles_closed_forms():
    k = stiffness_profile("paper")
    np.testing.assert_allclose(k(np.array([0.0, 1.0, 3.0])), [8000.0, 8800.0, 7200.0])
    assert stiffness_profile("step")(3.99) == 8000.0 and stiffness_profile("step")(4.0) == 20000.0
    np.testing.assert_allclose(stiffness_profile("ramp")(np.array([5.0, 7.0, 9.0])), [8000.0, 14000.0, 20000.0])
    np.testing.assert_allclose(force_profile("slope")(np.array([0.0, 2.5])), [30.0, 40.0])
    assert force_profile("sine")(0.5) == pytest.approx(35.0)


def test_metrics_on_synthetic_traces():
    t = np.arange(0, 10.0001, 0.004)
    fd = np.full(t.size, 30.0)
    over = 30.0 * (1 - np.exp(-t / 0.05)) + 12.0 * np.exp(-t / 0.1) * np.sin(np.pi * t / 0.1) * (t < 0.5)
    offset = np.where(t > 0.1, 29.7, 300.0 * t)                       # steady offset 0.3 N
    osc = 30.0 + 2.0 * np.sin(2 * np.pi * 5 * t)                      # sustained 5 Hz oscillation
    ripple = 30.0 + 0.4 * np.sin(np.pi * t / 2)                       # slow stiffness-like ripple
    lost = np.where((t > 1) & (t < 1.2), 0.0, 30.0)                   # contact lost for 0.2 s
    m = force_metrics(t, np.stack([over, offset, osc, ripple, lost]), fd)
    assert m["peak_N"][0] == pytest.approx(np.max(over))
    assert m["overshoot_N"][0] == pytest.approx(np.max(over) - 30.0)
    assert m["steady_state_error_N"][1] == pytest.approx(0.3, rel=1e-9)
    assert m["steady_state_error_N"][2] == pytest.approx(2.0 / math.sqrt(2), rel=1e-2)
    assert m["settling_time_s"][1] == pytest.approx(0.1, abs=1e-9)  # 300 t reaches 29.7 +- 0.6 at t = 0.1
    assert list(m["oscillating"]) == [False, False, True, False, False]
    assert list(m["contact_lost"]) == [False, False, False, False, True]
    assert list(m["stable"]) == [True, True, True, True, False]


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    ({"sigma": -0.01}, r"sigma must be in \[0, inf\), got -0.01"),
    ({"dt": 0.0}, r"dt must be in \(0, inf\), got 0"),
    ({"dt": -1e-3}, r"dt must be in \(0, inf\), got -0.001"),
    ({"t_end": 0.0}, r"t_end must be in \(0, inf\), got 0"),
    ({"controller": "pid"}, r"controller must be one of io-ic, io-aic, fuzzy-io-aic, fo-ic, fo-aic, fuzzy-fo-aic, got 'pid'"),
    ({"realisation": "tustin"}, r"realisation must be one of gl, oustaloup, beta_mapped, eq10, lubich2, lubich3, got 'tustin'"),
    ({"environment": "wall"}, r"environment must be one of paper, step, ramp, constant, fig9, got 'wall'"),
    ({"force": "pulse"}, r"force must be one of step, slope, sine, got 'pulse'"),
    ({"alpha": 2.5}, r"alpha must be in \(1, 2\] for the FO controllers, got 2.5"),
    ({"k_d": -1.0}, r"k_d must be in \[0, inf\), got -1"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        simulate_contact(**{"t_end": 0.1, **kwargs})


# ---------------------------------------------------------------- CLI and figures
def test_cli_json_all(capsys):
    from foanalysis.cli import main

    assert main(["simulate", "--controller", "all", "--t-end", "0.5", "--json"]) == 0
    out, _ = capsys.readouterr()
    doc = json.loads(out)
    assert [d["controller"] for d in doc] == list(CONTROLLER_NAMES)
    for d in doc:
        assert set(d["metrics"]) == {"peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable"}
        assert len(d["t"]) == len(d["force"]) == len(d["sigma"]) == 126
        assert d["metrics"]["peak_N"] == pytest.approx(max(d["force"]))
        assert "figure_7_overshoot_N" in d["paper"]


@pytest.mark.parametrize("argv, match", [
    (["--controller", "nope"], "controller must be one of"),
    (["--sigma", "-1"], r"sigma must be in \[0, inf\), got -1"),
    (["--dt", "0"], r"dt must be in \(0, inf\), got 0"),
    (["--t-end", "-2"], r"t_end must be in \(0, inf\), got -2"),
])
def test_cli_bad_input_one_line_exit_2(capsys, argv, match):
    import re

    from foanalysis.cli import main

    assert main(["simulate", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and re.search(match, err)


def test_figure_is_drawn_from_the_result():
    from foanalysis.plotting.simulation import plot_contact_force, plot_force_error

    res = compare_controllers(t_end=0.5, controllers=("io-aic", "fo-aic"))
    fig = plot_contact_force(res)
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[1].get_ydata(), res.force[1])
    assert ax.get_ylabel() == "contact force f_e [N]" and ax.lines[2].get_label() == "f_d"
    fig2 = plot_force_error(res, window=(0.2, 0.5))
    sel = (res.t >= 0.2) & (res.t <= 0.5)
    np.testing.assert_allclose(fig2.axes[0].lines[0].get_ydata(), res.force[0, sel] - 30.0)
    # the result's own .plot() draws the same figure (python-control's habit)
    ax3 = res.plot(window=(0.2, 0.5)).axes[0]
    np.testing.assert_allclose(ax3.lines[1].get_ydata(), res.force[1, sel])
    assert ax3.get_ylabel() == "contact force f_e [N]"


def test_scenario_figures_and_out_files(tmp_path, capsys):
    from foanalysis.cli import main
    from foanalysis.plotting.simulation import plot_fig3, plot_fig9
    from foanalysis.paper.simulation import fig3_scenario, fig9_scenario

    f3 = fig3_scenario(orders=(1.3, 1.7), t_end=0.2)
    assert set(f3) == {"step", "slope", "sine"}
    assert [r.controller for r in f3.values()] == [["fo-aic", "fo-aic", "io-aic"]] * 3
    fig = plot_fig3(f3)
    np.testing.assert_allclose(fig.axes[1].lines[0].get_ydata(), f3["slope"].force[0])
    f9 = fig9_scenario(t_end=0.3, env_options={"t_step": 0.1, "t_ramp": (0.1, 0.2)})
    assert np.all(f9["step"].k_e[f9["step"].t >= 0.1] == 20000.0) and f9["ramp"].k_e[-1] == 20000.0
    fig = plot_fig9(f9)
    # one panel per controller (rows) and stiffness profile (columns), each with its own run
    assert fig.axes[0].get_title() == "IO-IC, stiffness profile 'step'"
    assert fig.axes[1].get_title() == "IO-IC, stiffness profile 'ramp'"
    np.testing.assert_allclose(fig.axes[3].lines[0].get_ydata(), f9["ramp"].force[1])
    assert fig.axes[3].get_title() == "Fuzzy-IO-AIC, stiffness profile 'ramp'"
    js, png = tmp_path / "r.json", tmp_path / "r.png"
    assert main(["simulate", "--t-end", "0.2", "--out", str(js)]) == 0
    assert main(["simulate", "--t-end", "0.2", "--out", str(png)]) == 0
    assert json.loads(js.read_text())[0]["controller"] == "fo-aic"
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("kw,match", [
    (dict(dt=0.5, t_end=1.0), r"dt must be in \(0, 0.02\]"),
    (dict(dt=0.003, t_end=1.0), "whole number of sample periods dt=0.003"),
])
def test_sample_period_checked_against_plant_and_duration(kw, match):
    from foanalysis.errors import ParameterError
    from foanalysis.paper.simulation import simulate_contact

    with pytest.raises(ParameterError, match=match):
        simulate_contact("fo-aic", 0.05, **kw)


def test_diverged_run_warns_and_has_no_settling_or_steady_metrics():
    from foanalysis.errors import StabilityWarning
    from foanalysis.paper.simulation import simulate_contact

    with pytest.warns(StabilityWarning, match="diverged"):
        res = simulate_contact("io-aic", sigma=5.0, t_end=1.0)
    assert not np.isnan(res.t_diverged[0])
    assert np.isnan(res.metrics["settling_time_s"][0]) and np.isnan(res.metrics["steady_state_error_N"][0])
    assert not res.metrics["stable"][0]


def test_settling_needs_a_dwell_in_band():
    from foanalysis.paper.simulation.metrics import force_metrics

    t = np.linspace(0.0, 4.0, 1001)
    f = np.full((1, t.size), 30.0)
    f[0, -3] = 40.0  # out of band two samples before the end: not settled
    assert np.isnan(force_metrics(t, f, 30.0)["settling_time_s"][0])
    f[0, -3] = 30.0
    f[0, 100] = 40.0  # out of band early, then 3 s in band: settled right after it
    assert force_metrics(t, f, 30.0)["settling_time_s"][0] == pytest.approx(t[101])
