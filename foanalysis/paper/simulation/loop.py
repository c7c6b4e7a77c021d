"""The 1-DOF contact loop of Sec. 4.1, batched over parameter sets (one Python loop over time).

Model (SI units, ``x`` towards the environment, surface at ``x_e = 0``)
--------------------------------------------------------------------
* Robot: ``m x'' = u - f_e + F_f`` with ``m = 0.8 kg`` and friction
  ``F_f = -c_v v - F_c sign(v)`` (``c_v = 1``, ``F_c = 3 N``, Sec. 4.1).  The sign is regularised as
  ``tanh(v / v_s)`` with ``v_s = 2 mm/s`` so that the friction force is continuous and the plant can
  be integrated with fixed-step RK4; below ``v_s`` the robot creeps instead of sticking exactly.
* Environment: unilateral spring, ``f_e = k_e(t) max(x, 0)`` (compression positive);
  ``k_e(t)`` from :mod:`.environment`, evaluated at every RK4 stage.
* Plant integration: ``n_sub = 8`` fixed RK4 substeps per controller period (0.5 ms); the servo
  force is held over each substep, the impedance command is updated every ``dt = 4 ms``.
* Inner position controller (our choice; the paper assumes "stable tracking"): a joint servo running
  at the substep rate ``n_sub / T`` (2 kHz), mass-scaled PD with velocity feed-forward and force
  compensation, ``u = m_hat (k_p (x_ref - x) + k_v (v_ref - v)) + f_e`` with the model mass
  ``m_hat = 1 kg`` (true 0.8 kg), ``k_p = 3.6e5 s^-2``, ``k_v = 1200 s^-1`` (critically damped at
  600 rad/s for the model mass).  The reference is the ramp from ``x_c,k`` to ``x_c,k+1`` over each
  controller period (the ZOH impedance filter gives ``e_k+1`` at ``t_k``), so an infinitely stiff
  servo reproduces ideal tracking ``x(t_k) = x_c,k``.  Friction is not compensated (it is the
  disturbance).  A PD at the controller rate T (tried first) adds a sample of delay and makes the
  IO loops limit-cycle: see the report.
* Impedance filter: ``x_c = x_r - e``, ``e`` from :mod:`.impedance_filters` driven by
  ``u = e_f - w``, ``e_f = f_e - f_d`` (measured minus desired, the sign convention of
  :mod:`foanalysis.paper.bounds`), ``w`` the adaptive compensation force (:mod:`.controllers`).
  With ideal tracking (``x = x_c``) and ``x_r = x_e`` this is ``f_e = -k_e e``, eq. 10-13.
* Approach: the robot starts at ``x = -gap`` with speed ``speed``; the reference is
  ``x_r(t) = min(-gap + speed t, 0)``.  Default ``gap = 0, speed = 0``: at rest on the surface, the
  contact transient starts at t = 0 (Fig. 3, 7).
* A run diverges when ``|x| > 1 m``, ``|f_e| > 1e5 N`` or a value is not finite; it is then frozen
  (outputs hold their last finite values), flagged, and its divergence time recorded.
"""
import warnings
from dataclasses import dataclass, field

import numpy as np

from ...deprecation import oustaloup_settings, realisation_name
from ...errors import ParameterError, check_array, check_int, check_positive
from ...approx.oustaloup import DEFAULT_BAND, DEFAULT_ORDER
from ...limits import check_simulation, gl_window
from ..params import ContactScenario, ImpedanceParams
from ...results import delegate_plot
from .controllers import get_controller
from .environment import force_profile, stiffness_profile
from .fuzzy import DEFAULT_DEFUZZ, FuzzyScheduler, input_scales
from .impedance_filters import make_filter
from .metrics import force_metrics

__all__ = ["InnerLoop", "Approach", "RunGroup", "ContactResult", "simulate_batch", "PER_RUN_KEYS"]

# Parameters that may differ between the runs of one batch (``simulate_batch(per_run=...)``).
PER_RUN_KEYS = ("m_d", "b_d", "m", "m_hat", "c_v", "F_c", "k_e", "inner_kp", "inner_kv")

_X_MAX, _F_MAX = 1.0, 1e5


@dataclass(frozen=True)
class InnerLoop:
    """Inner position controller and plant-integration settings (module docstring).

    Attributes
    ----------
    kp : float
        Position gain of the mass-scaled servo in s^-2, > 0.
    kv : float
        Velocity gain in s^-1, >= 0.
    force_compensation : bool
        Add the measured contact force to the servo force.
    n_sub : int
        RK4 substeps per controller period, >= 1.
    v_s : float
        Velocity scale of the regularised Coulomb friction ``tanh(v / v_s)`` in m/s, > 0.
    """

    kp: float = 3.6e5
    kv: float = 1200.0
    force_compensation: bool = True
    n_sub: int = 8
    v_s: float = 2e-3

    def __post_init__(self):
        check_positive("kp", self.kp)
        check_positive("kv", self.kv, allow_zero=True)
        check_int("n_sub", self.n_sub, lo=1)
        check_positive("v_s", self.v_s)


@dataclass(frozen=True)
class Approach:
    """Start of the run: the robot at ``x = -gap`` moving at ``speed`` towards the surface.

    Attributes
    ----------
    gap : float
        Initial distance to the surface in m, >= 0.
    speed : float
        Approach speed in m/s, >= 0 (> 0 when ``gap > 0``).
    """

    gap: float = 0.0
    speed: float = 0.0

    def __post_init__(self):
        check_positive("gap", self.gap, allow_zero=True)
        check_positive("speed", self.speed, allow_zero=True)
        if self.gap > 0 and self.speed == 0:
            raise ParameterError(f"speed must be in (0, inf) when gap > 0, got {self.speed:g}")


@dataclass
class RunGroup:
    """A block of the batch sharing one controller and one realisation.

    Attributes
    ----------
    controller : str
        One of :data:`~foanalysis.paper.simulation.controllers.CONTROLLER_NAMES`.
    realisation : str
        FO realisation (:data:`~foanalysis.paper.simulation.impedance_filters.REALISATIONS`).
    sigma, alpha, k_d : ndarray
        Update rate (``sigma_max`` for the fuzzy controllers), FO order and elastic term per run,
        one shape.
    """

    controller: str
    realisation: str
    sigma: np.ndarray
    alpha: np.ndarray
    k_d: np.ndarray

    def __len__(self):
        return self.sigma.size


@dataclass
class ContactResult:
    """Traces and metrics of a batch of contact runs (B runs, N samples).

    Attributes
    ----------
    t : ndarray (N,)
    force, sigma, position, command : ndarray (B, N)
        Contact force (compression positive), update rate, robot position and position command.
    f_d, k_e : ndarray (N,)
        Desired force and environment stiffness.
    controller, realisation : list of str (B,)
    sigma_param, alpha, k_d : ndarray (B,)
        The swept parameters (``sigma_param`` is ``sigma_max`` for the fuzzy controllers).
    t_diverged : ndarray (B,)
        Time the run was stopped (NaN if it was not).
    metrics : dict of ndarray (B,)
    settings : dict
    """

    t: np.ndarray
    force: np.ndarray
    sigma: np.ndarray
    position: np.ndarray
    command: np.ndarray
    f_d: np.ndarray
    k_e: np.ndarray
    controller: list
    realisation: list
    sigma_param: np.ndarray
    alpha: np.ndarray
    k_d: np.ndarray
    t_diverged: np.ndarray
    metrics: dict
    settings: dict = field(default_factory=dict)

    def __len__(self):
        return self.force.shape[0]

    def run_dict(self, i, paper=None):
        """One run as the JSON object of ``foanalysis simulate --json`` (diverged runs end at the stop).

        Parameters
        ----------
        i : int
            The run.
        paper : dict, optional
            The paper's printed numbers for that run (:func:`paper_numbers`).
        """
        n = self.t.size if np.isnan(self.t_diverged[i]) else int(np.searchsorted(self.t, self.t_diverged[i])) + 1
        m = {k: self.metrics[k][i] for k in ("peak_N", "overshoot_N", "settling_time_s",
                                              "steady_state_error_N", "stable")}
        extra = {k: self.metrics[k][i] for k in ("diverged", "contact_lost", "oscillating", "growth_rate")}
        return {
            "controller": self.controller[i],
            "realisation": self.realisation[i],
            "sigma_param": float(self.sigma_param[i]),
            "alpha": float(self.alpha[i]),
            "k_d": float(self.k_d[i]),
            "t": self.t[:n],
            "force": self.force[i, :n],
            "sigma": self.sigma[i, :n],
            "metrics": m,
            "flags": extra,
            "paper": paper or {},
        }

    def as_dict(self):
        return {
            "t": self.t, "force": self.force, "sigma": self.sigma, "position": self.position,
            "command": self.command, "f_d": self.f_d, "k_e": self.k_e, "controller": self.controller,
            "realisation": self.realisation, "sigma_param": self.sigma_param, "alpha": self.alpha,
            "k_d": self.k_d, "t_diverged": self.t_diverged, "metrics": self.metrics,
            "settings": self.settings,
        }

    plot = delegate_plot("simulation.plot_contact_force")


def _rk4(x, v, u, ts, h, accel, k_e_fun):
    ka, kb, kc = k_e_fun(ts), k_e_fun(ts + 0.5 * h), k_e_fun(ts + h)
    a1 = accel(x, v, u, ka)
    x2, v2 = x + 0.5 * h * v, v + 0.5 * h * a1
    a2 = accel(x2, v2, u, kb)
    x3, v3 = x + 0.5 * h * v2, v + 0.5 * h * a2
    a3 = accel(x3, v3, u, kb)
    x4, v4 = x + h * v3, v + h * a3
    a4 = accel(x4, v4, u, kc)
    return x + h / 6.0 * (v + 2 * v2 + 2 * v3 + v4), v + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)


def _per_run_columns(per_run, B, p, sc):
    """Scalars from ``params``/``scenario`` or validated per-run arrays of shape (B,)."""
    per_run = dict(per_run or {})
    unknown = sorted(set(per_run) - set(PER_RUN_KEYS))
    if unknown:
        raise ParameterError(f"per_run keys must be among {', '.join(PER_RUN_KEYS)}, got {unknown[0]!r}")
    out = {"m_d": p.m_d, "b_d": p.b_d, "m": sc.m, "m_hat": sc.m_hat, "c_v": sc.c_v, "F_c": sc.F_c, "k_e": sc.k_e,
           "inner_kp": None, "inner_kv": None}  # None: the InnerLoop's gains
    for name, value in per_run.items():
        arr = check_array(name, value, lo=0, lo_open=name not in ("c_v", "F_c", "inner_kv"))  # friction, kv may be 0
        if arr.shape != (B,):
            raise ParameterError(f"per_run[{name!r}] must have one value per run, shape ({B},), got shape {arr.shape}")
        out[name] = arr
    return out


T_MAX = 0.02  # s, largest controller period the plant integration is made for


def simulate_batch(groups, params=None, scenario=None, environment="paper", force="step", t_end=10.0,
                   inner=None, approach=None, ideal_tracking=False, friction=True, unilateral=True,
                   memory=None, fuzzy_options=None, env_options=None, force_options=None,
                   band=DEFAULT_BAND, order=DEFAULT_ORDER, per_run=None, oustaloup_band=None, oustaloup_N=None):
    """Simulate all ``groups`` in one batch (one Python loop over time, numpy over the batch).

    Paper: eq. 7, eq. 11

    Parameters
    ----------
    groups : list of RunGroup
        Blocks of runs; each block has its own filter, the plant is shared.
    params : ImpedanceParams, optional
        ``m_d``, ``b_d`` (paper: 1, 44).
    scenario : ContactScenario, optional
        ``m``, ``m_hat``, ``c_v``, ``F_c``, ``dt``, ``k_e``, ``k_e_amplitude``, ``F_d``, and
        ``sigma_min``, the bottom of the fuzzy schedule (its top is each group's ``sigma``).
    environment, force : str
        Profiles of :mod:`.environment`.
    t_end : float
        Duration in s (> 0); ``round(t_end/dt) + 1`` samples.
    inner : InnerLoop, optional
    approach : Approach, optional
    ideal_tracking : bool
        If True the robot position equals the command (no plant, no friction): the assumption of
        the paper's stability analysis.
    friction : bool
        Include viscous and Coulomb friction.
    unilateral : bool
        If False the spring also pulls (used to test the linear model through contact loss).
    memory : int, optional
        GL short-memory window (samples); None = full memory.
    fuzzy_options : dict, optional
        Keyword arguments of :class:`.FuzzyScheduler` (``X_ef``, ``X_def``, ``defuzz``); the input
        scales default to ``|F_d|`` and ``10 |F_d|`` per second of ``scenario``
        (:func:`.fuzzy.input_scales`).
    band, order : (float, float), int
        Oustaloup filter of the ``oustaloup`` realisation: band ``(wb, wh)`` in rad/s and order
        (``2 order + 1`` sections).  ``oustaloup_band``, ``oustaloup_N``: deprecated spellings.
    per_run : dict of array_like, optional
        Values that differ between runs, one per run of the whole batch (groups concatenated):
        keys of :data:`PER_RUN_KEYS` (``m_d``, ``b_d``, ``m``, ``m_hat``, ``c_v``, ``F_c``, ``k_e``, and the
        inner servo's ``inner_kp``, ``inner_kv`` in place of ``inner.kp``, ``inner.kv``), each > 0 (``c_v``,
        ``F_c``, ``inner_kv`` >= 0).  They override ``params``/``scenario`` for those runs;
        ``k_e`` scales the whole stiffness profile by ``k_e / scenario.k_e`` (ripple, steps and
        ramps keep their relative size).  ``ContactResult.k_e`` stays the trace of ``scenario``.
    env_options : dict, optional
        Keyword arguments of :func:`.environment.stiffness_profile` (``k_high``, ``t_step``, ``t_ramp``).
    force_options : dict, optional
        Keyword arguments of :func:`.environment.force_profile` (``slope_rate``, ``sine_amplitude``, ``sine_freq``).
    oustaloup_band : (float, float), optional
        Deprecated spelling of ``band`` (DeprecationWarning); use ``band``.
    oustaloup_N : int, optional
        Deprecated spelling of ``order`` (DeprecationWarning); use ``order``.

    Returns
    -------
    ContactResult
    """
    p = ImpedanceParams() if params is None else params
    sc = ContactScenario() if scenario is None else scenario
    if p.rho != 0.0:
        # rho of eq. 6 is a constant of the frequency responses; here it is the adaptive state of eq. 11
        warnings.warn(f"params.rho = {p.rho:g} is not used by the contact simulator: the adaptive controllers start "
                      "from rho = 0 and the -ic ones have none (rho is the constant of eq. 6's frequency responses)",
                      UserWarning, stacklevel=2)
    inner = InnerLoop() if inner is None else inner
    approach = Approach() if approach is None else approach
    old_band = (None, None) if oustaloup_band is None else oustaloup_band  # deprecated spellings
    band, order = oustaloup_settings(band, order, "simulate_batch", wb=old_band[0], wh=old_band[1], N=oustaloup_N,
                                     default_order=DEFAULT_ORDER)
    t_end = check_positive("t_end", t_end)
    T = check_positive("dt", sc.dt)
    if T > T_MAX:
        # The plant takes 8 RK4 substeps per period against a stiff inner servo (600 rad/s):
        # beyond T_MAX the substep leaves RK4's stability region.
        raise ParameterError(f"dt must be in (0, {T_MAX:g}] s for the contact simulator, got {T:g}")
    n = int(round(t_end / T))
    if n < 1:
        raise ParameterError(f"t_end must be at least one sample period dt={T:g}, got {t_end:g}")
    if abs(n * T - t_end) > 1e-9 * max(1.0, t_end):
        raise ParameterError(f"t_end must be a whole number of sample periods dt={T:g}, got t_end={t_end:g} "
                             f"(t_end/dt = {t_end / T:.6g})")
    gl_runs = sum(len(g) for g in groups if get_controller(g.controller).fractional
                  and g.realisation in ("gl", "lubich2", "lubich3"))  # the memory-sum (convolution) filters
    window = gl_window(n, memory) if gl_runs else memory
    check_simulation(n, sum(len(g) for g in groups), T, t_end, gl_runs=gl_runs, memory=window)
    if window != memory:
        memory = window
        warnings.warn(f"{n + 1} samples: the GL filter uses a short-memory window of {memory} samples "
                      f"({memory * T:g} s) instead of the full memory (O(n^2) work); pass memory to choose")
    t = np.arange(n + 1) * T
    k_e_fun = stiffness_profile(environment, k_mean=sc.k_e, k_amplitude=sc.k_e_amplitude, **(env_options or {}))
    f_d = force_profile(force, F_d=sc.F_d, **(force_options or {}))(t)
    fuzzy_options = fuzzy_options or {}
    if "sigma_min" in fuzzy_options:
        raise ParameterError("fuzzy_options must not hold sigma_min: the simulator takes it from scenario.sigma_min "
                             f"(got sigma_min={fuzzy_options['sigma_min']!r})")
    # the scheduler's input scales follow the scenario's force step unless fuzzy_options give them
    fuzzy_settings = {**dict(zip(("X_ef", "X_def"), input_scales(sc.F_d))), "defuzz": DEFAULT_DEFUZZ, **fuzzy_options}
    unit_scheduler = None
    if any(get_controller(g.controller).fuzzy for g in groups):
        if sc.F_d == 0.0 and not {"X_ef", "X_def"} <= set(fuzzy_options):
            raise ParameterError("fuzzy_options must give X_ef and X_def when scenario.F_d = 0 (the default input "
                                 "scales of the fuzzy scheduler are |F_d| and 10 |F_d| per second)")
        # one unit scheduler: sigma = sigma_min + (sigma_max - sigma_min) s(e_f, de_f) with s in [0, 1],
        # so the batch needs no loop over sigma_max
        unit_scheduler = FuzzyScheduler(1.0, **fuzzy_settings)

    col = _per_run_columns(per_run, sum(len(g) for g in groups), p, sc)
    filters, slices, names, reals, start = [], [], [], [], 0
    adaptive = []
    sched = []
    for g in groups:
        spec = get_controller(g.controller)
        nb = len(g)
        kind = realisation_name(g.realisation) if spec.fractional else "io"
        alpha = g.alpha if spec.fractional else np.full(nb, 2.0)
        k_d = g.k_d if spec.elastic else np.zeros(nb)
        sl = slice(start, start + nb)
        md_g = col["m_d"][sl] if np.ndim(col["m_d"]) else col["m_d"]
        bd_g = col["b_d"][sl] if np.ndim(col["b_d"]) else col["b_d"]
        filters.append(make_filter(kind, md_g, bd_g, k_d, alpha, T, n, memory=memory,
                                   band=band, order=order))
        slices.append(slice(start, start + nb))
        start += nb
        names += [spec.name] * nb
        reals += [kind] * nb
        adaptive.append(spec.adaptive)
        if spec.fuzzy and np.any(g.sigma < sc.sigma_min):
            raise ParameterError(f"sigma must be in [sigma_min={sc.sigma_min:g}, inf) for {spec.name} (the top of its "
                                 f"fuzzy schedule), got {g.sigma[g.sigma < sc.sigma_min][0]:g}")
        sched.append(unit_scheduler if spec.fuzzy else None)
    B = start
    sigma_param = np.concatenate([g.sigma for g in groups])
    alpha_all = np.concatenate([g.alpha if get_controller(g.controller).fractional else np.full(len(g), 2.0)
                                for g in groups])
    kd_all = np.concatenate([g.k_d if get_controller(g.controller).elastic else np.zeros(len(g))
                             for g in groups])
    adaptive_mask = np.zeros(B, bool)
    for sl, a in zip(slices, adaptive):
        adaptive_mask[sl] = a

    m, m_hat = col["m"], col["m_hat"]
    c_v, F_c = (col["c_v"], col["F_c"]) if friction else (0.0, 0.0)
    k_e_tr = k_e_fun(t)  # the trace of ``scenario`` (per-run stiffness scales it)
    k_scale = 1.0
    if np.ndim(col["k_e"]):
        k_ref_fun = k_e_fun
        k_scale = col["k_e"] / sc.k_e

        def k_e_fun(tt):  # noqa: F811 - per-run stiffness: the profile scaled run by run
            return k_scale * k_ref_fun(tt)
    kp, kv, n_sub, v_s = inner.kp, inner.kv, inner.n_sub, inner.v_s
    if col["inner_kp"] is not None:  # per-run servo gains (a study over the inner-loop bandwidth: one batch)
        kp = col["inner_kp"]
    if col["inner_kv"] is not None:
        kv = col["inner_kv"]
    h = T / n_sub

    force_tr = np.zeros((B, n + 1))
    sigma_tr = np.zeros((B, n + 1))
    pos_tr = np.zeros((B, n + 1))
    cmd_tr = np.zeros((B, n + 1))

    x = np.full(B, -approach.gap)
    v = np.full(B, approach.speed)
    w = np.zeros(B)
    c_prev = np.zeros(B)
    sig_prev = np.zeros(B)
    ef_prev = None
    alive = np.ones(B, bool)
    t_div = np.full(B, np.nan)
    e = np.zeros(B)
    e_next = np.zeros(B)
    sig = np.zeros(B)

    def spring(xx, kk):
        return kk * (np.maximum(xx, 0.0) if unilateral else xx)

    def accel(xx, vv, uu, kk):
        return (uu - spring(xx, kk) - c_v * vv - F_c * np.tanh(vv / v_s)) / m

    for k in range(n + 1):
        tk = t[k]
        for f_, sl in zip(filters, slices):
            e[sl] = f_.output()
        x_r = min(-approach.gap + approach.speed * tk, 0.0)
        xc = x_r - e
        if ideal_tracking:
            x = np.where(alive, xc, x)
        fe = spring(x, k_e_tr[k] * k_scale)
        ef = fe - f_d[k]
        # sigma_k from the scheduler (fuzzy) or constant
        for sl, s_obj, g in zip(slices, sched, groups):
            if s_obj is None:
                sig[sl] = g.sigma
            else:
                de = np.zeros(len(g)) if ef_prev is None else (ef[sl] - ef_prev[sl]) / T
                sig[sl] = sc.sigma_min + (g.sigma - sc.sigma_min) * s_obj(ef[sl], de)
        # eq. 11 in force units: w_k = w_{k-1} + sigma_{k-1} c_{k-1}
        w = np.where(adaptive_mask & alive, w + sig_prev * c_prev, w)
        force_tr[:, k] = np.where(alive, fe, force_tr[:, k - 1] if k else 0.0)
        sigma_tr[:, k] = np.where(adaptive_mask, sig, 0.0)
        pos_tr[:, k] = x
        cmd_tr[:, k] = xc
        if k == n:
            break
        u_f = np.where(alive, ef - w, 0.0)
        for f_, sl in zip(filters, slices):
            f_.update(u_f[sl])
            e_next[sl] = f_.output()
        if not ideal_tracking:
            # The ZOH filter already knows e_{k+1}: the interpolator hands the servo the ramp from
            # x_c,k to x_c,k+1 over [t_k, t_k+1] (with its slope as velocity feed-forward), so that an
            # ideal servo puts the robot at x_c,k+1 at t_k+1 -- the ideal-tracking model below.
            xc_next = min(-approach.gap + approach.speed * (tk + T), 0.0) - e_next
            v_ref = (xc_next - xc) / T
            for j in range(n_sub):
                ts = tk + j * h
                x_ref = xc + v_ref * (j * h)
                fe_s = spring(x, k_e_fun(ts))
                u = m_hat * (kp * (x_ref - x) + kv * (v_ref - v)) + (fe_s if inner.force_compensation else 0.0)
                x, v = _rk4(x, v, np.where(alive, u, 0.0), ts, h, accel, k_e_fun)
        bad = alive & ~(np.isfinite(x) & np.isfinite(v) & np.isfinite(w) & np.isfinite(e)
                        & (np.abs(x) < _X_MAX) & (np.abs(fe) < _F_MAX))
        if bad.any():
            t_div[bad] = tk
            alive &= ~bad
            x = np.where(alive, x, pos_tr[:, k])
            x = np.nan_to_num(x)
            v = np.where(alive, v, 0.0)
        c_prev, sig_prev, ef_prev = -ef, sig.copy(), ef

    diverged = ~np.isnan(t_div)
    metrics = force_metrics(t, force_tr, f_d, diverged=diverged)
    settings = {
        # "T" and scenario["T"]: deprecated spellings of "dt", kept for JSON readers
        "environment": environment, "force": force, "t_end": t_end, "dt": T, "T": T, "ideal_tracking": ideal_tracking,
        "friction": friction, "unilateral": unilateral, "memory": memory,
        "inner": {"kp": kp if np.ndim(kp) == 0 else np.asarray(kp).tolist(),
                  "kv": kv if np.ndim(kv) == 0 else np.asarray(kv).tolist(),
                  "force_compensation": inner.force_compensation, "n_sub": n_sub, "v_s": v_s},
        "approach": {"gap": approach.gap, "speed": approach.speed},
        "impedance": {"m_d": p.m_d, "b_d": p.b_d}, "scenario": {**sc.as_dict(), "T": sc.dt},
        "per_run": sorted(per_run or ()),
        "fuzzy": fuzzy_settings,
    }
    return ContactResult(t, force_tr, sigma_tr, pos_tr, cmd_tr, f_d, k_e_tr, names, reals, sigma_param,
                         alpha_all, kd_all, t_div, metrics, settings)
