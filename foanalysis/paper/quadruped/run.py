"""The Sec. 4.2 experiment: drop, settle, trot, under joint PD or FO impedance (MuJoCo).

:func:`run_quadruped` runs one controller and returns a :class:`~.result.QuadrupedResult`;
:func:`contact_sensitivity` repeats it over MuJoCo soft-contact settings.
"""
import numpy as np

from ...deprecation import renamed_kwargs
from ...errors import ParameterError, check_int, check_positive, check_range
from ..params import PAPER_SCENARIO
from .cartesian import CartesianLegControl
from .contacts import fall_reason
from .controllers import (
    FO_PARAMS,
    PD_KD,
    PD_KP,
    FOAdmittance,
    FOImpedance,
    FOVelocityImpedance,
    direct_fo_torques,
    sampled_pd_torque,
    stance_torques,
)
from .gait import TrotGait
from .metrics import (
    CONTACT_THRESHOLD_N,
    gait_checks,
    landing_metrics,
    torque_metrics,
    tracking_rms,
    walk_failures,
    walking_metrics,
)
from .model import DIMS, LEGS, leg_fk, leg_ik, leg_index, load_model, set_servo_gains, set_trunk_height, trunk_state
from .result import QuadrupedResult  # defined there, re-exported here where it always was

__all__ = ["QuadrupedResult", "run_quadruped", "contact_sensitivity", "check_scenario", "PAPER_CLAIMS", "DEFAULT_SOLREF",
           "DEFAULT_SOLIMP"]

DEFAULT_SOLREF = (0.005, 1.0)
PD_MODES = ("cartesian", "servo", "sampled")
FO_FORMS = ("cartesian", "admittance", "direct")
DEFAULT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
def _paper_claims():
    # a view of foanalysis.paper.claims, where the numbers and their tolerances live
    from ..claims import FIG11_FO_LIMIT_N, FIG11_PD

    return {"pd": {"walking_peak_N": f"about {FIG11_PD.value:g}", "landing": "landing oscillation not damped"},
            "fo": {"walking_peak_N": f"below {FIG11_FO_LIMIT_N:g}", "landing": "landing oscillation not damped"}}


PAPER_CLAIMS = _paper_claims()


@renamed_kwargs(control_period="dt")
def check_scenario(t_end, drop_height, dt=PAPER_SCENARIO.dt):
    """Validate ``t_end`` in [dt, 60] s and ``drop_height`` in [0, 0.5] m; return floats.

    Parameters
    ----------
    t_end : float
        Simulated time (s).
    drop_height : float
        Gap between feet and ground at release (m).
    dt : float
        Controller sample period (s); ``control_period`` is its deprecated keyword.

    Returns
    -------
    (float, float)

    Raises
    ------
    ParameterError
        On a value out of range.
    """
    t_end = check_range("t_end", t_end, 0.0, 60.0, hi_open=False, why="s")
    if t_end < dt:
        raise ParameterError(f"t_end must be in [{dt:g}, 60] s (at least one control period), got {t_end:g}")
    drop_height = check_range("drop_height", drop_height, 0.0, 0.5, lo_open=False, hi_open=False, why="m")
    return t_end, drop_height


def _validate(controller, t_end, drop_height, timestep, control_period, pd_mode, fo_form):
    if controller not in ("pd", "fo"):
        raise ParameterError(f"controller must be one of 'pd', 'fo', got {controller!r}")
    if fo_form not in FO_FORMS:
        raise ParameterError(f"fo_form must be one of {', '.join(map(repr, FO_FORMS))}, got {fo_form!r}")
    if pd_mode not in PD_MODES:
        raise ParameterError(f"pd_mode must be one of {', '.join(map(repr, PD_MODES))}, got {pd_mode!r}")
    cart = (controller == "pd" and pd_mode == "cartesian") or (controller == "fo" and fo_form == "cartesian")
    # the Cartesian torque loop runs at 0.5 ms (see foanalysis.paper.quadruped.cartesian); the others at 4 ms
    timestep = 0.001 if timestep is None else timestep
    control_period = PAPER_SCENARIO.dt if control_period is None else control_period
    timestep = check_range("timestep", timestep, 0.0, 0.002, hi_open=False, why="s")
    control_period = check_range("dt", control_period, 0.0, 0.02, hi_open=False, why="s")
    n_sub = int(round(control_period / timestep))
    if n_sub < 1 or abs(n_sub * timestep - control_period) > 1e-9:
        raise ParameterError(f"dt must be a multiple of timestep={timestep:g}, got {control_period:g}")
    t_end, drop_height = check_scenario(t_end, drop_height, control_period)
    return t_end, drop_height, timestep, control_period, n_sub


@renamed_kwargs(control_period="dt")
def run_quadruped(controller="fo", t_end=5.0, drop_height=0.1, *, gait=None, solref=DEFAULT_SOLREF,
                  solimp=DEFAULT_SOLIMP, timestep=None, dt=None, fo_params=None,
                  pd_gains=(PD_KP, PD_KD), pd_mode="cartesian", fo_form="cartesian", force_filter_tau=0.006, memory=None,
                  sensitivity=(), fo_scheme="gl", model="planar"):
    """Drop the quadruped, let it settle, trot; record the foot contact forces (Sec. 4.2, Fig. 11).

    Parameters
    ----------
    controller : {"pd", "fo"}
        Joint PD (kp = 1e3, kd = 1e2) or FO impedance at the feet (m_d = 1, b_d = 50,
        k_d = 1000, alpha = 1.7), see :mod:`foanalysis.paper.quadruped.controllers`.  Both run the
        same trot references.
    t_end : float
        Simulated time (s), in (0, 60]; default 5 (drop + 1 s settling + 4 s = 8 trot cycles).
    drop_height : float
        Gap between feet and ground at release (m), in [0, 0.5]; default 0.1.
    gait : TrotGait, optional
        Foot references; default ``TrotGait()`` (trot from t = 1 s, 0.5 s cycle, 8 cm steps).
    solref, solimp : sequence
        MuJoCo soft-contact settings (see :func:`~foanalysis.paper.quadruped.model.load_model`).
    timestep : float
        Physics step (s), default 1 ms.
    dt : float
        Controller sample period (s), a multiple of ``timestep``; default 4 ms (Sec. 4.1).
        ``control_period`` is its deprecated keyword (and a deprecated key of ``settings``).
    fo_params : dict, optional
        Overrides of ``m_d, b_d, k_d, alpha`` for the FO impedance.
    pd_gains : (kp, kd)
        Joint PD gains.
    pd_mode : {"servo", "sampled"}
        ``"servo"`` (default): MuJoCo position servos, set points updated every control period.
        ``"sampled"``: the PD torque computed every control period and held (zero-order hold);
        with the paper's gains this is unstable (it exists to show that).
    fo_form : {"admittance", "direct"}
        FO realisation: ``"admittance"`` (default; position-based impedance, the paper's
        architecture: the measured foot force, averaged over the last control period, drives the
        FO admittance whose offset is added to the foot reference tracked by the joint PD) or
        ``"direct"`` (``tau = J^T F``, ``F = -(m_d D^alpha e + b_d de/dt + k_d e)``; diverges at
        touch-down with ``m_d = 1``, kept to show it).  In the admittance form the force error
        is ``f - f_d`` with ``f_d`` (vertical) the weight shared by the legs whose reference is in
        stance (the desired force of eq. 4), 0 for swing legs.
    force_filter_tau : float
        Time constant (s) of the first-order low-pass on the measured foot force (admittance
        form), in [0, 0.1]; default 6 ms.  0 = no filter: the standing robot then keeps a
        125 Hz (two-sample) limit cycle of about +-8 N on the front feet.
    memory : int, optional
        GL short-memory window (samples); None = full memory.
    model : {"planar", "3d"}
        The sagittal-plane robot (default) or the free floating base with a hip ab/ad joint per leg
        (roll allowed; :func:`~foanalysis.paper.quadruped.model.load_model`).  In 3d the Cartesian foot
        impedance acts along x, z and y (feet held under the hips, 3x3 leg Jacobian), the stance
        forces also correct roll (:meth:`~.cartesian.CartesianLegControl.stance_forces`), and the
        swing feet land on the ground under the tilted trunk, placed sideways on the roll rate
        (:data:`~.cartesian.ROLL_PLACEMENT`: no foot force has a moment about the line through two
        diagonal stance feet, so lateral balance in two-leg support is by foot placement).  That
        balance holds in a band of settings (the default 0.5 s trot on contact time constants
        0.004-0.02 s; a 0.4 s trot just misses the peak bound under PD, a 0.6 s trot falls over
        sideways): a 3d run that fails a walk check
        (:func:`~.metrics.walk_failures`) warns (``StabilityWarning``) with the failed checks.
    fo_scheme : {"gl", "lubich1", "lubich2", "lubich3"}
        Weights of the FO operator (shared kernel :mod:`foanalysis.time.online`): the paper's
        Grunwald-Letnikov (default) or Lubich's higher-order convolution quadrature.
    sensitivity : sequence of float
        Extra contact time constants (s): the run is repeated with ``solref = (tc, dampratio)``
        for each and ``metrics["contact_sensitivity"]`` lists the peaks of every setting (this
        run first).  Empty (default) = no repetition.

    Returns
    -------
    QuadrupedResult
        Metrics include ``peak_N``, ``peak_per_leg_N``, ``fell``, landing and walking metrics,
        torque peaks and smoothness.  A fall (trunk touching the ground, trunk below 0.12 m,
        |pitch| > 1 rad, or a MuJoCo instability) ends the run early with ``fell = True``.

    Raises
    ------
    ParameterError
        On any value outside its range.
    """
    import mujoco

    t_end, drop_height, timestep, control_period, n_sub = _validate(
        controller, t_end, drop_height, timestep, dt, pd_mode, fo_form)
    gait = TrotGait() if gait is None else gait
    if not isinstance(gait, TrotGait):
        raise ParameterError(f"gait must be a TrotGait, got {type(gait).__name__}")
    force_filter_tau = check_range("force_filter_tau", force_filter_tau, 0.0, 0.1, lo_open=False,
                                   hi_open=False, why="s")
    kp = check_positive("kp", pd_gains[0])
    kd = check_positive("kd", pd_gains[1], allow_zero=True)
    fo = dict(FO_PARAMS, **(fo_params or {}))
    unknown = set(fo) - set(FO_PARAMS)
    if unknown:
        raise ParameterError(f"fo_params keys must be in {sorted(FO_PARAMS)}, got {sorted(unknown)}")
    direct = controller == "fo" and fo_form == "direct"
    cart = (controller == "pd" and pd_mode == "cartesian") or (controller == "fo" and fo_form == "cartesian")
    servos = (controller == "pd" and pd_mode == "servo") or (controller == "fo" and fo_form == "admittance")
    kind = model
    model = load_model(servos=servos, solref=solref, solimp=solimp, timestep=timestep, kind=kind)
    if servos:
        set_servo_gains(model, kp, kd)
    data = mujoco.MjData(model)
    idx = leg_index(model)

    # initial state: stance pose, feet drop_height above the ground, at rest
    q0 = leg_ik(gait.position(0.0))
    data.qpos[idx.qpos] = q0
    set_trunk_height(model, data, idx, gait.stand_height + DIMS.foot_radius + drop_height)
    mujoco.mj_forward(model, data)

    n_ctrl = int(round(t_end / control_period))
    n = n_ctrl * n_sub
    t_rec = np.empty(n)
    f_rec = np.zeros((n, 4, 3))
    tau_rec = np.zeros((n, 4, 2))
    trunk_rec = np.zeros((n, 3))
    roll_rec = np.zeros(n)
    footz_rec = np.zeros((n, 4))
    qpos_rec = np.zeros((n_ctrl, model.nq))
    foot_rec = ref_rec = None
    if cart and kind == "3d":
        foot_rec, ref_rec = np.zeros((n_ctrl, 4, 2)), np.zeros((n_ctrl, 4, 2))
    imp = None
    if controller == "fo":
        cls = {"direct": FOImpedance, "admittance": FOAdmittance, "cartesian": FOVelocityImpedance}[fo_form]
        # one weight more than samples: the memory held after the last sample reaches back n_ctrl samples
        n_ch = 12 if cart and kind == "3d" else 8  # 4 feet x (x, z[, y])
        imp = cls(**fo, dt=control_period, n_steps=max(n_ctrl, 1) + 1, n_channels=n_ch, memory=memory,
                  scheme=fo_scheme)
    f_filt = np.zeros((4, 3))
    weight = DIMS.total_mass * -model.opt.gravity[2]
    lp_gain = 1.0 - np.exp(-control_period / force_filter_tau) if force_filter_tau > 0 else 1.0
    i_last = 0
    jac = np.zeros((3, model.nv))
    fell, fall_time, why, i = False, None, None, 0

    # references on the whole control grid at once (they do not depend on the state)
    t_ctrl = np.arange(n_ctrl) * control_period
    P_ref, V_ref, stance = gait.position(t_ctrl), gait.velocity(t_ctrl), gait.in_stance(t_ctrl)
    F_d = weight * gait.load_share(t_ctrl)  # desired vertical force per foot (eq. 4), N
    if cart:
        A_ref = (gait.velocity(t_ctrl + 1e-4) - gait.velocity(t_ctrl - 1e-4)) / 2e-4
        share = gait.load_share(t_ctrl)
        land = gait.landing_blend(t_ctrl)
        if controller == "pd":
            k_imp, b_imp, mem = kp, kd, None
        else:  # FO: newest GL term of m_d D^(alpha-1) edot inside the actuator, the memory sampled
            mem = imp.rate_kernel
            k_imp, b_imp = imp.k_d, imp.b_d + float(np.atleast_1d(mem.A0)[0])
        ctl = CartesianLegControl(model, idx, k_imp, b_imp, mem, gait.stand_height + DIMS.foot_radius, weight)
        A_ref = ctl.pad(A_ref)
    elif controller == "pd":
        Q_ref = leg_ik(P_ref, clip=True)
        QD_ref = (leg_ik(P_ref + 1e-4 * V_ref, clip=True) - Q_ref) / 1e-4
    for k in range(n_ctrl):
        p_ref, v_ref = P_ref[k], V_ref[k]
        q, qd = data.qpos[idx.qpos], data.qvel[idx.dof]
        if cart:
            # the stance force feed-forward goes to feet that touch the ground (measured over the last
            # period): pushed onto a foot in the air it would drive the foot into the ground
            touching = f_rec[max(i - n_sub, 0):i, :, 2].max(axis=0) > CONTACT_THRESHOLD_N if i else np.zeros(4, bool)
            sh = share[k] * touching
            sh = sh / sh.sum() if sh.sum() > 0 else sh
            if kind == "3d":
                p_ref, v_ref = ctl.ground_reference(data, p_ref, v_ref, land[k], gait.stand_height)
            else:
                p_ref, v_ref = ctl.pad(p_ref), ctl.pad(v_ref)
            ctrl_foot, data.ctrl[ctl.motors], _ = ctl.update(data, p_ref, v_ref, A_ref[k], sh,
                                                                 ~stance[k])
            data.ctrl[ctl.axes] = ctrl_foot
        elif controller == "fo" and not direct:
            # force "sensor": the ground force on each foot averaged over the last control period
            f_w = f_rec[i_last:i].mean(axis=0) if i > i_last else np.zeros((4, 3))
            f_filt += lp_gain * (f_w - f_filt)  # first-order sensor low-pass
            R = data.xmat[idx.trunk_body].reshape(3, 3)
            f_b = (f_filt @ R)[:, [0, 2]]  # R^T f per row: hip frame
            # force error f - f_d: f_d = the weight shared by the legs scheduled in stance (eq. 4)
            f_b[:, 1] -= F_d[k]
            offset = imp.displacement(f_b.ravel()).reshape(4, 2)
            # the offset enters the set point only: feeding its rate forward through kd = 1e2
            # closes a loop of gain ~kd / (l^2 h) that diverges within a few samples
            p_ref = p_ref + offset
            i_last = i
        if not cart and controller == "pd":
            q_ref, qd_ref = Q_ref[k], QD_ref[k]
        elif not cart and not direct:
            q_ref = leg_ik(p_ref, clip=True)
            qd_ref = (leg_ik(p_ref + 1e-4 * v_ref, clip=True) - q_ref) / 1e-4
        if cart:
            pass  # the foot actuators and motors are set above
        elif not direct:
            if servos:
                data.ctrl[idx.servo] = q_ref
                # feed-forward: kd qd_ref so the law is kd (qd_ref - qd), and J^T of the desired foot
                # force so the servo holds its set point under the scheduled load (no sag)
                data.ctrl[idx.motor] = kd * qd_ref + stance_torques(model, data, idx, F_d[k], jac)
            else:
                data.ctrl[idx.motor] = sampled_pd_torque(q, qd, q_ref, qd_ref, kp, kd)
        else:
            data.ctrl[idx.motor] = direct_fo_torques(model, data, idx, imp, p_ref, v_ref, jac)
        for j_sub in range(n_sub):
            if servos and not direct and j_sub:
                data.ctrl[idx.servo] = q_ref + qd_ref * (j_sub * timestep)
            elif cart and j_sub:  # the reference moves on between control samples
                data.ctrl[ctl.axes] = ctrl_foot + ctl.k * v_ref * (j_sub * timestep)
            mujoco.mj_step(model, data)
            t_rec[i] = data.time
            # ground force on each lower leg (only its foot collides): MuJoCo's per-body contact totals,
            # one C call instead of a Python loop over the contacts (equal to foot_forces, tested)
            mujoco.mj_rnePostConstraint(model, data)
            f_rec[i] = data.cfrc_ext[idx.lower_body, 3:]
            tau_rec[i] = data.qfrc_actuator[idx.dof]
            ts = trunk_state(model, data, idx)
            trunk_rec[i], roll_rec[i] = ts[:3], ts[3]
            footz_rec[i] = data.site_xpos[idx.foot_site, 2]  # kinematics of the step's start
            i += 1
        qpos_rec[k] = data.qpos
        if ref_rec is not None:  # the measured feet (x, z) and the references they tracked, at the sample end
            foot_rec[k] = data.actuator_length[ctl.axes[:, :2]]
            ref_rec[k] = p_ref[:, :2] + v_ref[:, :2] * control_period
        reason = fall_reason(model, data, idx, (*trunk_rec[i - 1], roll_rec[i - 1]))
        if reason:
            fell, fall_time, why = True, float(data.time), reason
            break
    t_rec, f_rec, tau_rec, trunk_rec, footz_rec = t_rec[:i], f_rec[:i], tau_rec[:i], trunk_rec[:i], footz_rec[:i]
    settings = {
        "controller": controller, "t_end": t_end, "drop_height_m": drop_height, "timestep": timestep,
        "dt": control_period, "control_period": control_period,  # "control_period": deprecated key of "dt"
        "solref": list(map(float, solref)),
        "solimp": list(map(float, solimp)), "integrator": "implicitfast",
        "pd": {"kp": kp, "kd": kd, "mode": pd_mode,
               "units": ["N/m", "N s/m"] if pd_mode == "cartesian" else ["N m/rad", "N m s/rad"]}
        if controller == "pd" else None,
        "fo": dict(fo, form=fo_form, pd_inner_loop={"kp": kp, "kd": kd} if fo_form == "admittance" else None,
                   force_filter_tau_s=force_filter_tau if fo_form == "admittance" else None,
                   desired_force=("weight shared by the stance feet (smooth load shares) + posture correction"
                                  if cart else "weight shared by the stance feet (smooth load shares), vertical")
                   if not direct else None,
                   scheme=fo_scheme,
                   realisation=("Grunwald-Letnikov (eq. 1-2), " if fo_scheme == "gl" else
                                f"Lubich convolution quadrature ({fo_scheme}), ") + ("full memory" if memory is None else
                                                                 f"short memory {memory} samples"))
        if controller == "fo" else None,
        "gait": gait.as_dict(), "model": DIMS.as_dict(), "weight_N": weight,
        "model_kind": kind,
        "planar_constraint": "trunk restricted to x, z, pitch (no roll, yaw or lateral motion)" if kind == "planar"
        else None,
        "feed_forward": ("leg gravity/Coriolis, swing inertia, stance forces with trunk height/pitch correction "
                         + ("and roll (least squares over the stance feet), swing feet landing on the ground under "
                            "the tilted trunk and placed sideways on the roll rate " if kind == "3d" else "")
                         + "(foanalysis.paper.quadruped.cartesian), the same for both controllers") if cart else None,
    }
    n_done = i // n_sub
    foot_p = leg_fk(qpos_rec[:n_done][:, idx.qpos])  # measured feet, hip frame, at each control sample end
    if ref_rec is not None:  # ab/ad legs: the feet from the foot actuators, against the references given them
        foot_p, ref_rec = foot_rec[:n_done], ref_rec[:n_done]
    metrics = _metrics(t_rec, f_rec, tau_rec, trunk_rec, footz_rec, gait, weight, timestep, controller)
    metrics.update(_checks(t_rec, f_rec[..., 2], foot_p, n_sub, control_period, gait, weight,
                           footz_rec - DIMS.foot_radius, ref_rec))
    walking = t_rec >= gait.t_walk + gait.ramp_cycles * gait.period
    metrics["roll_max_abs_rad"] = float(np.abs(roll_rec[:i][walking]).max()) if walking.any() else None
    metrics.update({"fell": fell, "fall_time_s": fall_time, "fall_reason": why,
                    "trunk_contact": why == "trunk touched the ground",
                    "mean_stance_peak": metrics.get("walking_step_peak_mean_N")})
    if kind == "3d" and not fell and walk_failures(metrics, weight):
        import warnings

        from ...errors import StabilityWarning

        # the 3d walk is sane at the defaults (tests); its lateral balance (foot placement on the roll
        # rate) holds in a band of settings, and a run outside it says so
        warnings.warn(f"3d {controller} walk is not physically sane here: {'; '.join(walk_failures(metrics, weight))}",
                      StabilityWarning, stacklevel=3)  # past the renamed_kwargs wrapper, at the caller
    if len(sensitivity):
        kw = dict(t_end=t_end, drop_height=drop_height, gait=gait, solimp=solimp, timestep=timestep,
                  dt=control_period, fo_params=fo_params, pd_gains=pd_gains, pd_mode=pd_mode,
                  fo_form=fo_form, force_filter_tau=force_filter_tau, memory=memory, fo_scheme=fo_scheme,
                  model=kind)
        rows = [_sens_row(solref, metrics)]
        rows += contact_sensitivity(controller, timeconsts=[float(v) for v in sensitivity],
                                    dampratios=(float(solref[1]),), **kw)
        metrics["contact_sensitivity"] = rows
    return QuadrupedResult(controller, t_rec, f_rec, tau_rec, trunk_rec, metrics, settings,
                           qpos_rec[: i // n_sub], gait.in_stance(t_rec))


def _checks(t, fz, foot_p, n_sub, control_period, gait, weight, clearance, p_ref=None):
    # issue 16's checks and the summary numbers of the JSON output (names beside the older ones)
    t_full = gait.t_walk + gait.ramp_cycles * gait.period
    out = gait_checks(t, fz, t_full, gait.period, weight, gait.in_stance(t), clearance=clearance)
    n = foot_p.shape[0]
    t_end_k = (np.arange(n) + 1) * control_period
    touching = fz[: n * n_sub].reshape(n, n_sub, 4).max(axis=1) > CONTACT_THRESHOLD_N
    free = (~gait.in_stance(t_end_k)) & ~touching & (t_end_k >= t_full)[:, None]
    out["tracking_rms"] = tracking_rms(foot_p, gait.position(t_end_k) if p_ref is None else p_ref, free)
    walk = t >= t_full
    out["peak_force"] = float(fz[walk].max()) if walk.any() else None
    out["trunk_contact"] = False  # a trunk contact ends the run as a fall; set by the caller
    return out


def _metrics(t, f, tau, trunk, foot_z, gait, weight, dt, controller):
    fz = f[..., 2]
    if fz.shape[0] == 0:
        return {"peak_N": None, "peak_per_leg_N": None}
    t_full = gait.t_walk + gait.ramp_cycles * gait.period  # full-amplitude trot from here
    m = {
        "peak_N": float(fz.max()),
        "peak_per_leg_N": {leg: float(v) for leg, v in zip(LEGS, fz.max(axis=0))},
        "walking_from_s": t_full,
    }
    m.update(landing_metrics(t, fz, weight, gait.t_walk, dt))
    m.update(walking_metrics(t, fz, t_full, dt, foot_z=foot_z, period=gait.period))
    m.update(torque_metrics(t, tau, t_full, dt))
    walk = t >= t_full
    if walk.sum() > 1:
        dist = trunk[walk][-1, 0] - trunk[walk][0, 0]
        m["walk_distance_m"] = float(dist)
        m["walk_speed_m_per_s"] = float(dist / (t[walk][-1] - t[walk][0]))
        m["trunk_height_mean_m"] = float(trunk[walk][:, 1].mean())
        m["pitch_max_abs_rad"] = float(np.abs(trunk[walk][:, 2]).max())
    claim = PAPER_CLAIMS[controller]
    wp = m.get("walking_peak_N")
    m["paper_claims"] = dict(claim)
    if wp is not None:
        # the verdicts and their tolerances live in foanalysis.paper.claims (one source for the report too)
        from ..claims import FIG11_FO_LIMIT_N, FIG11_PD, fig11_fo_peak_verdict, fig11_pd_peak_verdict

        if controller == "fo":
            verdict = fig11_fo_peak_verdict(wp)
            crit = f"largest walking peak < {FIG11_FO_LIMIT_N:g} N"
        else:
            verdict = fig11_pd_peak_verdict(m.get("walking_step_peak_mean_N"))
            lo, hi = FIG11_PD.interval
            crit = f"mean stance peak within {lo:g}-{hi:g} N ({FIG11_PD.reason})"
        m["paper_claims"]["walking_peak_holds"] = verdict == "holds"
        m["paper_claims"]["walking_peak_verdict"] = verdict
        m["paper_claims"]["criterion"] = crit
    m["paper_claims"]["landing_damped_here"] = m.get("landing_settle_time_s") is not None
    return m


def contact_sensitivity(controller="fo", timeconsts=(0.004, 0.005, 0.01, 0.02), dampratios=(1.0,), **kw):
    """Peak forces against MuJoCo's soft-contact ``solref = (timeconst, dampratio)``.

    Parameters
    ----------
    controller : {"pd", "fo"}
        The controller.
    timeconsts : sequence of float
        Contact time constants (s).
    dampratios : sequence of float
        Contact damping ratios.
    **kw
        Other keyword arguments of :func:`run_quadruped`.

    Returns
    -------
    list of dict
        One per setting (stable order): ``solref``, ``peak_N``, ``landing_peak_N``,
        ``walking_peak_N``, ``walking_step_peak_mean_N``, ``fell``.
    """
    rows = []
    for tc in timeconsts:  # a handful of full simulations: nothing to vectorise
        for dr in dampratios:
            rows.append(_sens_row((tc, dr), run_quadruped(controller, solref=(tc, dr), **kw).metrics))
    return rows


def _sens_row(solref, m):
    return {"solref": [float(solref[0]), float(solref[1])], "peak_N": m["peak_N"],
            "landing_peak_N": m.get("landing_peak_N"), "walking_peak_N": m.get("walking_peak_N"),
            "walking_step_peak_mean_N": m.get("walking_step_peak_mean_N"), "fell": m["fell"]}
