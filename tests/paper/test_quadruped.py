"""Tests of the Sec. 4.2 quadruped experiment (MuJoCo).  Oracles: the paper's masses, MuJoCo's own
kinematics and per-body contact totals (cfrc_ext), the weight of the robot, closed forms of the GL
derivative, a high-precision inverse Laplace transform (mpmath) of the FO admittance step response,
and the alpha -> 2 limit."""
import json
import math
import subprocess
import sys

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mujoco  # noqa: E402  (a dependency: never skip)

from foanalysis.errors import ParameterError  # noqa: E402
from foanalysis.paper.quadruped.contacts import foot_forces  # noqa: E402
from foanalysis.paper.quadruped.controllers import FOAdmittance, FOImpedance  # noqa: E402
from foanalysis.paper.quadruped.gait import TrotGait  # noqa: E402
from foanalysis.paper.quadruped.metrics import contact_episodes, landing_metrics, moving_average, walking_metrics
from foanalysis.paper.quadruped.model import DIMS, LEGS, leg_fk, leg_ik, leg_index, load_model  # noqa: E402
from foanalysis.paper.quadruped.run import run_quadruped  # noqa: E402

G = 9.81


@pytest.fixture(autouse=True)
def _no_mujoco_log_in_repo(tmp_path, monkeypatch):
    # MuJoCo appends warnings to ./MUJOCO_LOG.TXT; keep them out of the working tree.
    monkeypatch.chdir(tmp_path)


@pytest.fixture(scope="module")
def stand_runs():
    gait = TrotGait(t_walk=50.0)  # never walks: stand after the drop
    return {c: run_quadruped(c, t_end=1.5, drop_height=0.0, gait=gait) for c in ("pd", "fo")}


# ---------------------------------------------------------------- model
def test_masses_match_sec_4_2():
    m = load_model()
    body = lambda name: m.body_mass[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)]  # noqa: E731
    assert body("trunk") == pytest.approx(2.0, abs=1e-12)
    for leg in LEGS:
        assert body(f"{leg}_upper") == pytest.approx(0.5, abs=1e-12)
        assert body(f"{leg}_lower") == pytest.approx(0.5, abs=1e-12)
    assert m.body_subtreemass[m.body("trunk").id] == pytest.approx(6.0, abs=1e-12)
    assert DIMS.total_mass == 6.0
    assert m.nu == 24 and m.opt.timestep == 0.001  # 8 motors, 8 joint servos, 8 Cartesian foot actuators


def test_fo_model_has_no_servo_gain():
    servos = [f"{leg}_{j}_pd" for leg in LEGS for j in ("hip", "knee")]
    motors = [f"{leg}_{j}_tau" for leg in LEGS for j in ("hip", "knee")]
    m = load_model(servos=False)
    for name in servos:  # by name, through MuJoCo's own lookup
        a = m.actuator(name)
        assert a.gainprm[0] == 0 and np.all(a.biasprm[1:3] == 0)
    m = load_model(servos=True)
    for name in servos:
        assert m.actuator(name).gainprm[0] == 1e3 and m.actuator(name).biasprm[2] == -1e2
    for name in motors:  # the torque motors are untouched
        assert m.actuator(name).gainprm[0] == 1.0


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.1, 0.1), st.floats(-0.37, -0.12))  # inside the 0.384 m reach
def test_ik_fk_roundtrip(x, z):
    p = np.array([x, z])
    assert np.allclose(leg_fk(leg_ik(p)), p, atol=1e-12)
    assert leg_ik(p)[1] < 0  # knees back


def test_fk_and_jacobian_against_mujoco():
    m = load_model()
    d = mujoco.MjData(m)
    idx = leg_index(m)
    rng = np.random.default_rng(0)
    q = np.column_stack((rng.uniform(-1, 1, 4), rng.uniform(-2.5, -0.2, 4)))
    d.qpos[idx.qpos] = q
    mujoco.mj_forward(m, d)  # trunk level, at the origin: trunk frame = world frame shifted
    hips = d.xpos[idx.trunk_body] + idx.hip_offset
    rel = d.site_xpos[idx.foot_site] - hips
    assert np.allclose(rel[:, [0, 2]], leg_fk(q), atol=1e-12)
    assert np.allclose(rel[:, 1], 0, atol=1e-12)
    jac = np.zeros((3, m.nv))
    eps = 1e-7
    for j in range(4):
        mujoco.mj_jacSite(m, d, jac, None, idx.foot_site[j])
        num = np.column_stack([(leg_fk(q[j] + eps * e) - leg_fk(q[j] - eps * e)) / (2 * eps) for e in np.eye(2)])
        assert np.allclose(jac[[0, 2]][:, idx.dof[j]], num, atol=1e-7)


def test_ik_out_of_reach_raises():
    with pytest.raises(ParameterError, match=r"foot target out of reach: \|p\| must be in \[0.034, 0.384\] m, got 0.5"):
        leg_ik(np.array([0.3, -0.4]))


# ---------------------------------------------------------------- contact forces
@pytest.mark.parametrize("controller", ["pd", "fo"])
def test_standing_total_foot_force_equals_weight(stand_runs, controller):
    r = stand_runs[controller]
    late = r.t > 1.2
    total = r.forces[late].sum(axis=1)  # (n, 3)
    assert not r.metrics["fell"]
    assert np.allclose(total[:, 2], 6.0 * G, rtol=2e-3)
    assert np.allclose(total[:, :2], 0.0, atol=0.05 * 6.0 * G)


def _settled_state(t_end):
    m = load_model()
    d = mujoco.MjData(m)
    idx = leg_index(m)
    q = leg_ik(np.array([0.03, -0.3]))
    d.qpos[idx.qpos] = q
    d.ctrl[idx.servo] = q
    d.qpos[m.joint("rootz").qposadr[0]] = 0.30 + 0.02 + 0.05 - m.body("trunk").pos[2]
    d.qpos[m.joint("rooty").qposadr[0]] = 0.05  # pitched: front feet land first, unequal loads
    for _ in range(int(t_end / m.opt.timestep)):
        mujoco.mj_step(m, d)
    return m, d, idx


@pytest.mark.parametrize("t_end", [0.115, 0.16, 0.4, 1.5])
def test_contact_recording_matches_mujoco_cfrc_ext(t_end):
    m, d, idx = _settled_state(t_end)
    f, trunk_contact = foot_forces(m, d, idx.foot_geom, idx.trunk_geom)
    mujoco.mj_rnePostConstraint(m, d)
    assert not trunk_contact
    # cfrc_ext rows are (torque, force) in world axes; only the feet touch anything
    assert np.allclose(f, d.cfrc_ext[idx.lower_body][:, 3:], atol=1e-9, rtol=1e-9)
    if t_end == 1.5:
        assert f[:, 2].sum() == pytest.approx(6.0 * G, rel=2e-3)


def test_decimation_preserves_peaks():
    r = run_quadruped("pd", t_end=0.6, drop_height=0.05)
    t, f = r.decimated(0.004)
    assert f.max() == pytest.approx(r.metrics["peak_N"], abs=1e-12)
    assert np.allclose(np.diff(t), 0.004)
    doc = r.as_dict(0.004)
    assert set(doc["forces"]) == set(LEGS) and len(doc["t"]) == len(doc["forces"]["FL"]) == 150
    assert max(max(v) for v in doc["forces"].values()) == pytest.approx(r.metrics["peak_N"], abs=1e-3)


# ---------------------------------------------------------------- FO machinery
@pytest.mark.parametrize("h", [1e-2, 1e-3])
def test_gl_order_two_is_exact_second_difference(h):
    imp = FOImpedance(alpha=2.0, dt=h, n_steps=50, n_channels=1)
    t = np.arange(50) * h
    d2 = np.array([imp.frac_derivative([ti * ti])[0] for ti in t])
    assert np.allclose(d2[2:], 2.0, rtol=1e-9)  # D^2 t^2 = 2 once the three-point stencil is full


def test_gl_fractional_derivative_of_t_squared_converges():
    # D^1.7 t^2 = Gamma(3) / Gamma(1.3) t^0.3 (Riemann-Liouville, lower terminal 0)
    exact = 2.0 / math.gamma(1.3)
    errs = []
    for h in (1e-2, 5e-3, 2.5e-3):
        n = int(round(1.0 / h)) + 1
        imp = FOImpedance(alpha=1.7, dt=h, n_steps=n, n_channels=1)
        vals = [imp.frac_derivative([(i * h) ** 2])[0] for i in range(n)]
        errs.append(abs(vals[-1] - exact))
    assert errs[-1] < 1e-2 * exact
    assert errs[0] / errs[1] == pytest.approx(2.0, rel=0.1) and errs[1] / errs[2] == pytest.approx(2.0, rel=0.1)


def test_impedance_alpha_two_is_integer_order_law():
    h, m_d, b_d, k_d = 0.004, 1.0, 50.0, 1000.0
    rng = np.random.default_rng(1)
    e, ed = rng.normal(size=(30, 8)), rng.normal(size=(30, 8))
    io = FOImpedance(m_d, b_d, k_d, 2.0, dt=h, n_steps=30)
    near = FOImpedance(m_d, b_d, k_d, 2.0 - 1e-7, dt=h, n_steps=30)
    f_io = np.array([io.force(e[n], ed[n]) for n in range(30)])
    f_near = np.array([near.force(e[n], ed[n]) for n in range(30)])
    e_pad = np.vstack((np.zeros((2, 8)), e))
    d2 = (e_pad[2:] - 2 * e_pad[1:-1] + e_pad[:-2]) / h**2
    assert np.allclose(f_io, -(m_d * d2 + b_d * ed + k_d * e), rtol=1e-12, atol=1e-9)
    assert np.allclose(f_near, f_io, rtol=1e-4, atol=1e-3)


@pytest.mark.parametrize("alpha", [1.3, 1.7, 2.0])
def test_admittance_step_matches_inverse_laplace(alpha):
    # unit force step into Y(s) = 1 / (m_d s^alpha + b_d s + k_d): x(t) = L^-1[Y(s)/s]
    m_d, b_d, k_d, h = 1.0, 50.0, 1000.0, 1e-4
    ts = (0.02, 0.05, 0.1, 0.2)
    exact = [float(mp.invertlaplace(lambda s: 1 / (s * (m_d * s**alpha + b_d * s + k_d)), t, method="talbot"))
             for t in ts]
    n = int(round(0.2 / h)) + 1
    adm = FOAdmittance(m_d, b_d, k_d, alpha, dt=h, n_steps=n, n_channels=1)
    d = np.array([adm.displacement([1.0])[0] for _ in range(n)])
    got = [d[int(round(t / h))] for t in ts]
    assert np.allclose(got, exact, atol=2e-6)  # first-order scheme: 0.2 % of the final value 1/k_d


def test_admittance_alpha_to_two_is_continuous():
    n = 400
    ys = {}
    for a in (2.0, 2.0 - 1e-6, 1.999):
        adm = FOAdmittance(alpha=a, dt=0.004, n_steps=n, n_channels=1)
        ys[a] = np.array([adm.displacement([math.sin(0.05 * i)])[0] for i in range(n)])
    assert np.allclose(ys[2.0 - 1e-6], ys[2.0], atol=1e-9)
    assert np.max(np.abs(ys[1.999] - ys[2.0])) < 2e-3 * np.max(np.abs(ys[2.0]))


def test_short_memory_window_matches_truncated_sum():
    L, n = 5, 20
    x = np.linspace(0, 1, n) ** 2
    full = FOImpedance(alpha=1.7, dt=0.01, n_steps=n, n_channels=1, memory=L)
    got = np.array([full.frac_derivative([v])[0] for v in x])
    w = np.concatenate(([1.0], np.cumprod(1 - 2.7 / np.arange(1, L))))  # eq. 2 by hand
    ref = np.array([sum(w[i] * x[k - i] for i in range(min(L, k + 1))) for k in range(n)]) / 0.01**1.7
    assert np.allclose(got, ref, rtol=1e-12)


# ---------------------------------------------------------------- experiment
@pytest.mark.parametrize("controller", ["pd", "fo"])
def test_default_scenario_walks_without_falling(controller):
    r = run_quadruped(controller, t_end=3.0)
    m = r.metrics
    assert not m["fell"] and m["fall_time_s"] is None
    assert m["walk_distance_m"] > 0.2  # forward trot, ~0.3 m/s
    assert m["walking_steps"] >= 8
    assert set(m["peak_per_leg_N"]) == set(LEGS)
    assert m["peak_N"] == pytest.approx(max(m["peak_per_leg_N"].values()))
    assert m["walking_peak_N"] <= m["peak_N"]


def test_sampled_pd_with_paper_gains_diverges_and_is_flagged():
    r = run_quadruped("pd", t_end=0.5, drop_height=0.0, pd_mode="sampled")
    assert r.metrics["fell"] and r.t[-1] < 0.5
    assert r.metrics["fall_reason"]


def test_direct_fo_with_heavy_mass_falls_but_light_mass_stands():
    # the sampled direct form needs a foot heavier than a threshold that grows with m_d
    fell = run_quadruped("fo", t_end=1.0, drop_height=0.1, fo_form="direct", fo_params={"m_d": 2.0})
    assert fell.metrics["fell"] and fell.metrics["fall_time_s"] < 1.0
    ok = run_quadruped("fo", t_end=1.0, drop_height=0.0, fo_form="direct", fo_params={"m_d": 0.01})
    assert not ok.metrics["fell"]


def test_gait_reference_is_continuous_and_trots():
    g = TrotGait()
    t = np.arange(0.0, 4.0, 1e-4)
    p = g.position(t)
    assert np.max(np.abs(np.diff(p, axis=0))) < 1e-4  # no jump (max speed ~0.5 m/s)
    assert np.allclose(p[:, 0], p[:, 3]) and np.allclose(p[:, 1], p[:, 2])  # diagonal pairs
    full = t > g.t_walk + g.period
    st_ = g.in_stance(t[full])
    v = g.velocity(t[full])[..., 0][st_ & (np.abs(p[full][..., 1] + g.stand_height) < 1e-12)]
    assert np.allclose(np.median(v), -g.step_length / (g.duty * g.period), rtol=1e-6)


def test_contact_episodes_and_landing_metrics_on_synthetic_signals():
    f = np.zeros(100)
    f[10:20] = 5
    f[24:30] = 7  # gap of 4 < 10: same step
    f[60:70] = 3
    assert contact_episodes(f, min_gap=10) == [(10, 30), (60, 70)]
    assert contact_episodes(np.zeros(5)) == []
    x = np.arange(10.0)
    assert np.allclose(moving_average(x, 3)[1:-1], np.convolve(x, np.ones(3) / 3, mode="valid"))
    # damped total force W (1 + e^{-t/tau} cos(2 pi 20 t)) from t = 0.1: settles when 1.5e^{-t/tau} < 0.1 W
    dt, W, tau = 1e-3, 60.0, 0.05
    t = np.arange(0, 1.0, dt)
    tot = np.where(t >= 0.1, W * (1 + 1.5 * np.exp(-(t - 0.1) / tau) * np.cos(2 * np.pi * 20 * (t - 0.1))), 0.0)
    lm = landing_metrics(t, np.column_stack([tot / 4] * 4), W, 0.9, dt)
    assert lm["touchdown_s"] == pytest.approx(0.1, abs=dt)
    assert 0.05 < lm["landing_settle_time_s"] < tau * math.log(15) + 0.03
    assert lm["landing_oscillation_peaks"] >= 2 and lm["landing_decay_ratio"] < 1


def test_walking_metrics_steps_and_touchdown_speed_on_synthetic_signals():
    dt = 1e-3
    t = np.arange(0, 1.0, dt)
    fz = np.zeros((t.size, 4))
    z = np.full((t.size, 4), 0.05)
    for j, (t0, peak) in enumerate([(0.2, 40.0), (0.3, 55.0), (0.5, 70.0), (0.6, 20.0)]):
        on = (t >= t0) & (t < t0 + 0.2)
        fz[on, j] = 2.0 + (peak - 2.0) * (1.0 - (t[on] - t0) / 0.2)  # impact-like: peak at touch-down
        before = (t < t0) & (t > t0 - 0.05)
        z[before, j] = 0.02 + 0.4 * (t0 - t[before])  # falling at 0.4 m/s onto the ground
        z[on, j] = 0.02
    wm = walking_metrics(t, fz, 0.1, dt, foot_z=z)
    assert wm["walking_steps"] == 4
    assert [round(v[0], 6) for v in wm["walking_step_peaks_N"].values()] == pytest.approx([40, 55, 70, 20], abs=0.01)
    assert wm["walking_peak_N"] == pytest.approx(70, abs=0.01)
    assert wm["walking_touchdown_speed_mean_m_per_s"] == pytest.approx(0.4, rel=1e-6)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    ({"controller": "lqr"}, r"controller must be one of 'pd', 'fo', got 'lqr'"),
    ({"t_end": 0.0}, r"t_end must be in \(0, 60\] s, got 0"),
    ({"t_end": 100.0}, r"t_end must be in \(0, 60\] s, got 100"),
    ({"t_end": 0.001}, r"t_end must be in \[0.004, 60\] s \(at least one control period\), got 0.001"),
    ({"drop_height": -0.1}, r"drop_height must be in \[0, 0.5\] m, got -0.1"),
    ({"dt": 0.0035}, r"dt must be a multiple of timestep=0.001, got 0.0035"),
    ({"solref": (0.001, 1.0)}, r"solref timeconst must be in \[0.002, inf\)"),
    ({"fo_params": {"alpha": 2.5}}, r"alpha must be in \(1, 2\] for the FO impedance, got 2.5"),
    ({"fo_params": {"beta": 0.7}}, r"fo_params keys must be in"),
    ({"fo_form": "hybrid"}, r"fo_form must be one of 'cartesian', 'admittance', 'direct', got 'hybrid'"),
    ({"pd_mode": "x"}, r"pd_mode must be one of 'cartesian', 'servo', 'sampled', got 'x'"),
    ({"t_end": float("nan")}, r"t_end must be finite"),
    ({"force_filter_tau": -1.0}, r"force_filter_tau must be in \[0, 0.1\] s, got -1"),
])
def test_bad_input_raises(kwargs, match):
    kw = {"controller": "fo", "t_end": 0.1} | kwargs
    with pytest.raises(ParameterError, match=match):
        run_quadruped(**kw)


@pytest.mark.parametrize("kwargs, match", [
    ({"duty": 1.0}, r"duty must be in \(0, 1\), got 1"),
    ({"period": 0.0}, r"period must be in \(0, inf\), got 0"),
    ({"swing_height": 0.5}, r"swing_height must be in \[0, 0.1\], got 0.5"),
    ({"step_length": 0.2, "stand_height": 0.37}, r"hypot\(step/2, height\) must be in \(0, 0.374\) m, got 0.3"),
])
def test_bad_gait_raises(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        TrotGait(**kwargs)


# ---------------------------------------------------------------- CLI and plot
def _cli(*args):
    return subprocess.run([sys.executable, "-m", "foanalysis", "quadruped", *args], capture_output=True, text=True)


def test_cli_json_is_one_document_per_run():
    p = _cli("--t-end", "2", "--json", "--no-sensitivity")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)["runs"]
    assert [d["controller"] for d in doc] == ["pd", "fo"]
    for d in doc:
        assert set(d["forces"]) == set(LEGS) and len(d["t"]) == len(d["forces"]["RR"]) == 500
        m = d["metrics"]
        assert m["fell"] is False
        assert m["peak_N"] == pytest.approx(max(m["peak_per_leg_N"].values()))
        assert max(max(v) for v in d["forces"].values()) == pytest.approx(m["peak_N"], abs=1e-3)


@pytest.mark.parametrize("args, match", [
    (("--t-end", "-1"), "t_end must be in"),
    (("--drop-height", "2"), "drop_height must be in"),
    (("--t-end", "0.001"), "t_end must be in [0.004, 60] s"),
    (("--solref", "0.01"), "--solref must have 2 values"),
    (("--solref", "a,b"), "--solref must be a comma-separated list"),
    (("--controller", "lqr"), "invalid choice"),
])
def test_cli_bad_input_one_line_exit_2(args, match):
    p = _cli(*args, "--json")
    assert p.returncode == 2 and p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and match in lines[0] and "Traceback" not in p.stderr


def test_plot_draws_the_result_traces():
    from foanalysis.plotting.quadruped import plot_quadruped_forces

    rs = [run_quadruped(c, t_end=0.4, drop_height=0.02) for c in ("pd", "fo")]
    fig = plot_quadruped_forces(rs)
    assert len(fig.axes) == 2
    for ax, r in zip(fig.axes, rs):
        t, f = r.decimated(0.004)
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for j, leg in enumerate(LEGS):
            assert np.allclose(lines[leg].get_ydata(), f[:, j]) and np.allclose(lines[leg].get_xdata(), t)
        assert ax.get_ylabel() == "foot contact force [N]"
    assert fig.axes[-1].get_xlabel() == "time [s]"
    assert all(not ax.patches for ax in fig.axes)  # 0.4 s: no walk yet, so no stance shading
    # the paper's values drawn as reference lines when given
    fig = plot_quadruped_forces(rs, paper={"pd": (70.0, "paper: about 70 N"), "fo": (50.0, "paper: below 50 N")})
    for ax, (val, lab) in zip(fig.axes, ((70.0, "paper: about 70 N"), (50.0, "paper: below 50 N"))):
        ref = {ln.get_label(): ln for ln in ax.get_lines()}[lab]
        assert list(ref.get_ydata()) == [val, val]


def test_offscreen_frames_or_clean_skip():
    # Skip only when the machine has no off-screen GL (probed on its own); a crash of the renderer
    # on a machine that has GL fails the test.
    env = dict(__import__("os").environ, MUJOCO_GL="egl")
    probe = subprocess.run([sys.executable, "-c", "from foanalysis.paper.quadruped.render import gl_available\n"
                            "ok, why = gl_available(); print(ok, why)"], capture_output=True, text=True, env=env)
    assert probe.returncode == 0, probe.stderr
    if not probe.stdout.startswith("True"):
        pytest.skip(f"no off-screen GL here: {probe.stdout.strip()[-200:]}")
    code = (
        "import warnings\n"
        "from foanalysis.paper.quadruped.run import run_quadruped\n"
        "from foanalysis.paper.quadruped.render import render_result_frames\n"
        "from foanalysis.plotting.quadruped import render_quadruped_frames\n"
        "r = run_quadruped('pd', t_end=0.2, drop_height=0.0)\n"
        "fr = render_result_frames(r, times=(0.0, 0.2), width=64, height=48)\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    old = render_quadruped_frames(r, times=(0.2,), width=64, height=48)\n"
        "assert any(issubclass(x.category, DeprecationWarning) for x in w)\n"
        "assert (old[0][1] == fr[-1][1]).all()\n"
        "print(len(fr), fr[0][1].shape, float(fr[0][1].std()), fr[-1][0])\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    parts = p.stdout.strip().split()
    assert parts[0] == "2" and "(48, 64, 3)" in p.stdout
    assert float(parts[-2]) > 1.0  # not a blank image
    assert float(parts[-1]) == pytest.approx(0.2)


def test_plotting_layer_does_not_load_the_model():
    import inspect

    import foanalysis.plotting.quadruped as pq

    src = inspect.getsource(pq)
    assert "load_model" not in src and "quadruped.model" not in src


def _zoh_mass_loop_radius(M, h=0.004, m_d=1.0, b_d=50.0, k_d=1000.0):
    # exact ZOH discretisation of M x'' = F with F_k = -(m_d (x_k - 2x_{k-1} + x_{k-2})/h^2 + b_d v_k + k_d x_k)
    F = -np.array([m_d / h**2 + k_d, b_d, -2 * m_d / h**2, m_d / h**2])
    A = np.zeros((4, 4))
    A[0] = np.array([1, h, 0, 0]) + h * h / (2 * M) * F
    A[1] = np.array([0, 1, 0, 0]) + h / M * F
    A[2, 0] = A[3, 2] = 1.0
    return np.max(np.abs(np.linalg.eigvals(A)))


def _simulate_mass(M, alpha, n=1500, h=0.004):
    imp = FOImpedance(alpha=alpha, dt=h, n_steps=n, n_channels=1)
    x, v = 0.01, 0.0
    for _ in range(n):
        f = imp.force([x], [v])[0]
        x, v = x + h * v + h * h / (2 * M) * f, v + h / M * f
        if abs(x) > 1e3:
            return math.inf
    return abs(x)


def test_direct_impedance_needs_a_heavy_foot_at_4ms():
    # threshold from the exact discrete loop (alpha = 2), then the GL implementation on both sides of it
    lo, hi = 0.01, 5.0
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if _zoh_mass_loop_radius(mid) < 1 else (mid, hi)
    assert hi == pytest.approx(0.567, abs=2e-3)
    with np.errstate(all="ignore"):
        assert _simulate_mass(0.8 * hi, 2.0) == math.inf
        assert _simulate_mass(1.25 * hi, 2.0) < 1e-6
        # alpha = 1.7 tolerates a lighter foot, but not 0.1 kg; the paper's foot needs m_d << 1
        assert _simulate_mass(0.1, 1.7) == math.inf and _simulate_mass(0.2, 1.7) < 1e-6
    m = load_model(servos=False)
    d = mujoco.MjData(m)
    idx = leg_index(m)
    d.qpos[idx.qpos] = leg_ik(np.array([0.0, -0.3]))
    mujoco.mj_forward(m, d)
    Mfull = np.zeros((m.nv, m.nv))
    try:
        mujoco.mj_fullM(m, d, Mfull)  # MuJoCo >= 4
    except TypeError:
        mujoco.mj_fullM(m, Mfull, d.qM)  # MuJoCo 3
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, idx.foot_site[0])
    lam = np.linalg.eigvalsh(np.linalg.inv(jac[[0, 2]] @ np.linalg.solve(Mfull, jac[[0, 2]].T)))
    assert 0.139 < lam[0] < 0.567 < lam[1]  # lightest foot direction: between the alpha = 1.7 and 2 thresholds


def test_walking_steps_follow_gait_cycles_and_bounces_are_counted():
    # Two 0.5 s cycles; leg FL bounces twice in its first stance (3 episodes), all legs one stance per cycle.
    dt = 1e-3
    t = np.arange(0.0, 1.0 + dt / 2, dt)
    fz = np.zeros((t.size, 4))
    for j in range(4):
        for c, peak in enumerate((50.0 + 10 * j, 80.0 + 10 * j)):
            on = (t >= c * 0.5 + 0.1) & (t < c * 0.5 + 0.3)
            fz[on, j] = peak
    bounce = (t >= 0.15) & (t < 0.17) | (t >= 0.2) & (t < 0.22)
    fz[bounce, 0] = 0.0
    wm = walking_metrics(t, fz, 0.0, dt, period=0.5)
    assert wm["walking_steps"] == 8
    assert wm["walking_step_peaks_N"]["FL"] == [50.0, 80.0]
    assert wm["walking_step_peak_mean_N"] == pytest.approx(np.mean([50, 60, 70, 80, 80, 90, 100, 110]))
    assert wm["walking_contact_episodes_per_step"] == pytest.approx(10 / 8)


# ---------------------------------------------------------------- issue 16: sane walk, force law, study
@pytest.fixture(scope="module")
def walk_runs():
    return {c: run_quadruped(c, t_end=2.5) for c in ("pd", "fo")}


@pytest.mark.parametrize("controller", ["pd", "fo"])
def test_walk_force_balance_progress_no_trunk_contact(walk_runs, controller):
    m = walk_runs[controller].metrics
    assert abs(m["weight_balance"] - 1.0) < 0.05  # cycle-averaged summed vertical force = weight
    assert m["stances"] >= 6 and m["contacts_per_stance_max"] == 1  # no bounce: one contact per stance
    assert m["trunk_contact"] is False and not m["fell"]
    assert m["walk_distance_m"] > 0.5 * TrotGait().speed * (2.5 - 1.5)  # forward progress
    assert m["pitch_max_abs_rad"] < 0.15 and abs(m["trunk_height_mean_m"] - 0.32) < 0.01  # height, pitch held


def test_weight_balance_is_recomputed_from_the_traces(walk_runs):
    r = walk_runs["pd"]
    t_from, T = r.metrics["walking_from_s"], r.settings["gait"]["period"]
    n = int((r.t[-1] - t_from) / T + 1e-9)
    sel = (r.t >= t_from) & (r.t < t_from + n * T)
    assert r.metrics["weight_balance"] == pytest.approx(r.forces[sel, :, 2].sum(axis=1).mean() / (6.0 * G), rel=1e-3)


def test_free_air_tracking_is_millimetric_for_both(walk_runs):
    rms = {c: r.metrics["tracking_rms"] for c, r in walk_runs.items()}
    assert rms["pd"] < 5e-3 and rms["fo"] < 5e-3
    assert abs(rms["fo"] - rms["pd"]) < 2e-3  # comparable: same stiffness and feed-forward, different dynamics


def test_old_forms_still_run():
    # the former defaults stay selectable: joint servo PD and the FO admittance around it
    for c, kw in (("pd", {"pd_mode": "servo"}), ("fo", {"fo_form": "admittance"})):
        r = run_quadruped(c, t_end=1.2, drop_height=0.0, **kw)
        assert not r.metrics["fell"] and r.metrics["peak_N"] > 0


def test_gait_checks_count_bounces_on_synthetic_signals():
    from foanalysis.paper.quadruped.metrics import gait_checks

    dt, T = 1e-3, 0.5
    t = np.arange(0.0, 2 * T + dt / 2, dt)  # two whole cycles
    stance = np.zeros((t.size, 4), bool)
    stance[:, 0] = (np.mod(t, T) >= 0.1) & (np.mod(t, T) < 0.4)
    fz = np.where(stance, 40.0, 0.0)
    gap = (t > 0.2) & (t < 0.203)
    fz[gap, 0] = 0.0  # one bounce in the first stance: two episodes
    out = gait_checks(t, fz, 0.0, T, 24.0, stance)
    assert out["stances"] == 2 and out["contacts_per_stance_max"] == 2
    assert out["contacts_per_stance"] == pytest.approx(1.5)
    loaded = np.count_nonzero(fz[:1000, 0])  # ~300 loaded samples per cycle, of 1000 in the two cycles
    assert 590 < loaded < 600
    assert out["weight_balance"] == pytest.approx(40.0 * loaded / 1000 / 24.0, rel=1e-12)


def _gl_binomial_sum(alpha, n, k):
    # closed-form GL sums: sum_i w_i^(alpha) x_{n-i} is the z^n coefficient of (1 - z)^alpha X(z):
    # x = 1 (k = 0): X = 1/(1 - z), (-1)^n binom(alpha - 1, n); x_j = j (k = 1): X = z/(1 - z)^2,
    # (-1)^(n-1) binom(alpha - 2, n - 1)
    m = n - k
    return 0.0 if m < 0 else float((-1) ** m * mp.binomial(alpha - 1 - k, m))


@pytest.mark.parametrize("alpha", [1.3, 1.7])
def test_fo_force_law_on_a_fixed_leg_against_closed_form(alpha):
    # The leg is held still; its foot reference is offset by a constant e0 (and, on the second axis,
    # a ramp): the commanded torques must equal J^T F with F = -(m_d D^alpha e + k_d e), D^alpha by
    # the GL sums in closed form and J from the two-link kinematics (neither from the package).
    from foanalysis.paper.quadruped.controllers import direct_fo_torques

    m_d, b_d, k_d, h, n = 1.0, 50.0, 1000.0, 0.004, 12
    m = load_model(servos=False)
    d = mujoco.MjData(m)
    idx = leg_index(m)
    q = np.array([[0.3, -0.9]] * 4)
    d.qpos[idx.qpos] = q
    mujoco.mj_forward(m, d)
    l1, l2 = 0.209, 0.175  # Mini Cheetah's hip and knee links (quadruped.xml)
    q1, q12 = q[0, 0], q[0, 0] + q[0, 1]
    p = np.array([-l1 * np.sin(q1) - l2 * np.sin(q12), -l1 * np.cos(q1) - l2 * np.cos(q12)])
    J = np.array([[-l1 * np.cos(q1) - l2 * np.cos(q12), -l2 * np.cos(q12)],
                  [l1 * np.sin(q1) + l2 * np.sin(q12), l2 * np.sin(q12)]])
    imp = FOImpedance(m_d, b_d, k_d, alpha, dt=h, n_steps=n)
    jac = np.zeros((3, m.nv))
    e0, c = 0.01, 0.002
    for k in range(n):
        e = np.array([e0, c * k])  # x: constant, z: ramp
        tau = direct_fo_torques(m, d, idx, imp, np.tile(p - e, (4, 1)), np.zeros((4, 2)), jac)
        D = np.array([e0 * _gl_binomial_sum(alpha, k, 0), c * _gl_binomial_sum(alpha, k, 1)]) / h**alpha
        F = -(m_d * D + k_d * e)
        assert np.allclose(tau, np.tile(J.T @ F, (4, 1)), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("scheme", ["lubich2", "lubich3"])
def test_higher_order_fo_schemes_converge_on_a_ramp(scheme):
    # D^alpha t = t^(1 - alpha) / Gamma(2 - alpha) (Riemann-Liouville): error falls with h faster than GL's
    alpha, errs = 1.7, []
    for h in (0.01, 0.005):
        n = int(round(0.5 / h)) + 1
        imp = FOImpedance(alpha=alpha, dt=h, n_steps=n, n_channels=1, scheme=scheme)
        vals = [imp.frac_derivative([i * h])[0] for i in range(n)]
        errs.append(abs(vals[-1] - 0.5 ** (1 - alpha) / math.gamma(2 - alpha)))
    assert errs[1] < errs[0] / 3.0  # order >= 2 (GL's first order would give / 2)


def test_study_verdict_thresholds_and_a_tiny_parallel_study():
    from foanalysis.paper.quadruped.study import sensitivity_study, study_verdict

    assert [study_verdict(f) for f in (1.0, 0.8, 0.5, 0.2, 0.0, None)] == [
        "holds", "holds", "inconclusive", "does not hold", "does not hold", "inconclusive"]
    s = sensitivity_study((("FO b_d", "b_d", (25.0, 100.0)),), t_end=2.0, workers=2, matched=False)
    serial = sensitivity_study((("FO b_d", "b_d", (25.0, 100.0)),), t_end=2.0, workers=1, matched=False)
    assert s.rows == serial.rows  # the workers change nothing
    below = [r["fo"]["mean_stance_peak"] < r["pd"]["mean_stance_peak"] for r in s.rows]
    assert s.fo_below_pd_fraction == pytest.approx(sum(below) / 2) and s.verdict == study_verdict(sum(below) / 2)
    assert s.rows[0]["pd"] == s.rows[1]["pd"]  # b_d is an FO parameter: PD's run is the same
    with pytest.raises(ParameterError, match="study parameter must be one of"):
        sensitivity_study((("x", "kp", (1.0,)),))
    fig = s.plot()  # the figure draws the study's numbers
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    assert np.allclose(lines["FO mean stance peak"].get_ydata(), [r["fo"]["mean_stance_peak"] for r in s.rows])
    assert np.allclose(lines["PD largest peak"].get_ydata(), [r["pd"]["peak_force"] for r in s.rows])
    assert s.verdict in fig.texts[0].get_text() or s.verdict in fig._suptitle.get_text()


def test_cli_json_has_per_controller_summary_and_deprecated_list():
    p = _cli("--t-end", "2", "--json", "--no-sensitivity", "--controller", "pd")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    for k in ("weight_balance", "contacts_per_stance", "peak_force", "mean_stance_peak", "tracking_rms"):
        assert k in doc["pd"]
    assert doc["runs"][0]["metrics"]["mean_stance_peak"] == doc["pd"]["mean_stance_peak"]
    old = _cli("--t-end", "1", "--json-list", "--no-sensitivity", "--controller", "pd")
    assert old.returncode == 0 and "--json-list is deprecated" in old.stderr
    assert [d["controller"] for d in json.loads(old.stdout)] == ["pd"]


def test_fig11_shades_the_scheduled_stances(walk_runs):
    from foanalysis.plotting.quadruped import plot_quadruped_forces

    r = walk_runs["pd"]
    fig = plot_quadruped_forces(r)
    spans = fig.axes[0].patches
    g = TrotGait()
    # FL's stance windows after t_walk, from the gait's own phase (duty 0.6 of each 0.5 s cycle)
    starts = [t for t in np.arange(g.t_walk, r.t[-1], 1e-3) if g.in_stance(t)[0] and not g.in_stance(t - 1e-3)[0]]
    assert len(spans) == len(starts) + 1  # the first span starts at t_walk, mid-stance
    x0 = sorted(p.get_x() for p in spans)
    assert x0[0] == pytest.approx(g.t_walk, abs=2e-3)
    assert np.allclose(x0[1:], starts, atol=2e-3)


@pytest.mark.parametrize("alpha", [1.5, 1.7])
def test_cartesian_fo_force_on_a_fixed_leg_against_closed_form(alpha):
    # The default FO form on a leg held still while its reference moves at -c: edot = c for every
    # sample, so m_d D^(alpha-1) edot is c m_d h^(1-alpha) sum_{i<=n} w_i^(alpha-1), whose partial
    # sums are (-1)^n binom(alpha - 2, n).  MuJoCo's own actuator force (newest term as the actuator
    # damping, memory in ctrl) must equal -(k_d e + b_d c + that) after every control sample.
    from foanalysis.paper.quadruped.cartesian import CartesianLegControl
    from foanalysis.paper.quadruped.controllers import FOVelocityImpedance

    m_d, b_d, k_d, h, n, c = 1.0, 50.0, 1000.0, 0.004, 10, 0.05
    m = load_model(servos=False)
    d = mujoco.MjData(m)
    idx = leg_index(m)
    d.qpos[idx.qpos] = leg_ik(np.array([0.02, -0.3]))
    mujoco.mj_forward(m, d)
    imp = FOVelocityImpedance(m_d, b_d, k_d, alpha, dt=h, n_steps=n + 1)  # the memory after sample n needs w_(n+1)
    A0 = m_d * h ** (1 - alpha)  # w_0 = 1
    ctl = CartesianLegControl(m, idx, k_d, b_d + A0, imp.rate_kernel, 0.32, 58.86)
    p = d.actuator_length[idx.foot_imp].copy()  # the held feet, hip frame
    for k in range(n):
        p_ref = p + np.array([0.01, -0.005]) + c * k * h * np.array([1.0, 0.0])  # e_x = -0.01 - c k h
        v_ref = np.tile([c * 1.0, 0.0], (4, 1))  # reference moves at +c in x: edot_x = -c
        ctrl, _, f_d = ctl.update(d, p_ref, v_ref, np.zeros((4, 2)), np.zeros(4), np.zeros(4, bool))
        assert np.all(f_d == 0)
        d.ctrl[idx.foot_imp] = ctrl
        mujoco.mj_forward(m, d)
        F = d.actuator_force[idx.foot_imp]
        e = p - p_ref
        partial = float((-1) ** (k + 1) * mp.binomial(alpha - 2, k + 1))  # sum_{i <= k+1} w_i^(alpha-1)
        want_x = -(k_d * e[:, 0] + b_d * (-c) + m_d * h ** (1 - alpha) * (-c) * partial)
        want_z = -(k_d * e[:, 1])
        assert np.allclose(F[:, 0], want_x, rtol=1e-10, atol=1e-9)
        assert np.allclose(F[:, 1], want_z, rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("pitch, roll", [(0.1, 0.0), (0.0, 0.05), (-0.07, 0.0)])
def test_trunk_state_of_the_3d_model_from_its_quaternion(pitch, roll):
    from foanalysis.paper.quadruped.model import trunk_state

    m = load_model(kind="3d")
    d = mujoco.MjData(m)
    idx = leg_index(m)
    a = m.joint("root").qposadr[0]
    # a rotation by pitch about y, or by roll about x: q = (cos(t/2), sin(t/2) * axis)
    q = (np.array([math.cos(pitch / 2), 0, math.sin(pitch / 2), 0]) if pitch
         else np.array([math.cos(roll / 2), math.sin(roll / 2), 0, 0]))
    d.qpos[a:a + 3] = (0.1, 0.0, 0.33)
    d.qpos[a + 3:a + 7] = q
    s = trunk_state(m, d, idx)
    assert s[0] == pytest.approx(0.1) and s[1] == pytest.approx(0.33)
    assert s[2] == pytest.approx(pitch, abs=1e-12) and s[3] == pytest.approx(roll, abs=1e-12)
    mujoco.mj_forward(m, d)  # and MuJoCo's own rotation matrix agrees: R[0, 2] = sin(pitch), R[2, 1] = sin(roll)
    R = d.xmat[idx.trunk_body].reshape(3, 3)
    assert R[0, 2] == pytest.approx(math.sin(pitch), abs=1e-12) and R[2, 1] == pytest.approx(math.sin(roll), abs=1e-12)


def test_3d_model_has_mini_cheetah_abad_joints_and_the_paper_masses():
    m = load_model(kind="3d")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    idx = leg_index(m)
    assert idx.leg_dofs.shape == (4, 3) and idx.foot_axes.shape == (4, 3)
    assert m.body_subtreemass[m.body("trunk").id] == pytest.approx(6.0, abs=1e-5)  # ab/ad bodies ~massless
    for leg in LEGS:
        j = m.joint(f"{leg}_abad")
        assert np.allclose(j.axis, (1, 0, 0)) and j.armature[0] == pytest.approx(63e-6 * 6 ** 2, rel=1e-3)
        sign = 1 if leg[1] == "L" else -1
        assert m.body(f"{leg}_abad").pos[1] == pytest.approx(sign * 0.049)  # MiniCheetah.h _bodyWidth / 2
        # at zero angles the foot stands under the hip pitch joint, _abadLinkLength = 0.062 m further out
        assert d.site(f"{leg}_foot").xpos[1] == pytest.approx(sign * 0.111, abs=1e-12)
    assert leg_index(load_model()).abad_dof is None  # the planar legs stay 2-DOF


def test_3d_stance_forces_make_the_asked_force_and_moments_on_four_feet():
    from foanalysis.paper.quadruped.cartesian import CartesianLegControl
    from foanalysis.paper.quadruped.model import trunk_state

    m = load_model(servos=False, kind="3d")
    d = mujoco.MjData(m)
    idx = leg_index(m)
    d.qpos[idx.qpos] = leg_ik(np.tile([0.0, -0.3], (4, 1)))
    d.qpos[m.joint("root").qposadr[0] + 2] = 0.33
    d.qpos[m.joint("root").qposadr[0] + 3:][:4] = (math.cos(0.02), math.sin(0.02), 0, 0)  # roll 0.04 rad
    mujoco.mj_forward(m, d)
    ctl = CartesianLegControl(m, idx, 1e3, 1e2, None, 0.32, 6 * G)
    f = ctl.stance_forces(d, np.full(4, 0.25))
    _, z, pitch, roll, zdot, wy = trunk_state(m, d, idx)
    p, _ = ctl.foot_state(d)
    x, y = idx.hip_offset[:, 0] + p[:, 0], idx.hip_offset[:, 1] + p[:, 2]
    g = ctl.g
    # oracle: the virtual-model wrench (height, pitch, roll) itself, reached by the four feet
    assert f.sum() == pytest.approx(6 * G + g["k_z"] * (0.32 - z) - g["d_z"] * zdot, rel=1e-3)
    assert -(f * x).sum() == pytest.approx(-g["k_pitch"] * pitch - g["d_pitch"] * wy, abs=0.05)
    assert (f * y).sum() == pytest.approx(-g["k_roll"] * roll, rel=2e-2)


@pytest.fixture(scope="module")
def walk_runs_3d():
    return {c: run_quadruped(c, t_end=2.5, model="3d") for c in ("pd", "fo")}


def test_3d_model_runs_without_a_warning_and_rejects_unknown_kinds():
    import warnings

    from foanalysis.errors import StabilityWarning

    with warnings.catch_warnings():
        warnings.simplefilter("error", StabilityWarning)  # no longer experimental
        run_quadruped("pd", t_end=0.1, model="3d")
    with pytest.raises(ParameterError, match="model kind must be one of 'planar', '3d', got 'x'"):
        load_model(kind="x")


@pytest.mark.parametrize("controller", ["pd", "fo"])
def test_3d_walk_balance_contacts_progress_roll(walk_runs_3d, controller):
    r = walk_runs_3d[controller]
    m = r.metrics
    assert r.settings["model_kind"] == "3d" and not m["fell"] and m["trunk_contact"] is False
    assert abs(m["weight_balance"] - 1.0) < 0.05
    assert m["stances"] >= 6 and m["contacts_per_stance_max"] == 1
    assert m["walk_distance_m"] > 0.5 * TrotGait().speed * (2.5 - 1.5)
    assert 0.0 < m["roll_max_abs_rad"] < 0.1  # roll is free, and held small
    # the static load of a stance foot is half the weight (two feet down): no impact, so the mean
    # stance peak stays within 3 times it and the largest within 4 times (the planar walk: 1.6-2.5 times)
    static = 6 * G / 2
    assert m["mean_stance_peak"] < 3 * static and m["peak_force"] < 4 * static
    from foanalysis.paper.quadruped.metrics import walk_failures

    assert walk_failures(m, 6 * G) == []


def test_3d_slow_trot_warns_with_the_failed_checks():
    # lateral balance by foot placement holds in a band of settings: a 0.6 s trot (0.24 s of two-leg
    # support per half cycle instead of 0.2 s) leaves it, the trunk tipping about the support diagonal
    from foanalysis.errors import StabilityWarning

    with pytest.warns(StabilityWarning, match=r"3d pd walk is not physically sane here: .*\|roll\| up to"):
        run_quadruped("pd", t_end=2.5, model="3d", gait=TrotGait(period=0.6))


def test_walk_failures_names_each_failed_check():
    from foanalysis.paper.quadruped.metrics import walk_failures

    ok = {"weight_balance": 1.01, "contacts_per_stance_max": 1, "fell": False, "trunk_contact": False,
          "peak_force": 100.0, "roll_max_abs_rad": 0.05}
    assert walk_failures(ok, 6 * G) == []
    assert walk_failures(dict(ok, roll_max_abs_rad=None, weight_balance=None), 6 * G) == []  # too short: no verdict
    bad = dict(ok, weight_balance=1.2, contacts_per_stance_max=2, peak_force=200.0, roll_max_abs_rad=0.2)
    got = walk_failures(bad, 6 * G)
    assert len(got) == 4 and got[0].startswith("weight balance 1.200") and "2 contact episodes" in got[1]
    assert "walking peak 200 N" in got[2] and "|roll| up to 0.200" in got[3]


def test_matched_tuning_equalises_free_air_tracking():
    from foanalysis.paper.quadruped.study import matched_tuning

    m = matched_tuning(t_end=2.0, iterations=5)
    assert 0.25 < m["pd_gain_scale"] < 1.0  # with the paper's gains PD tracks tighter than FO
    assert abs(m["tracking_rms_gap"]) < 0.1 * m["fo"]["tracking_rms"]
    assert m["fo_below_pd"] == (m["fo"]["mean_stance_peak"] < m["pd"]["mean_stance_peak"])
