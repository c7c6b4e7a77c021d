"""The discrete controller in the sampled loop with the continuous plant through a zero-order hold.

::

    r --(+)-- e_k --> C_d(z) --> u_k --> ZOH --> u(t) --> P(s) --(sampled at t_k)--> y_k
         -|                                                                        |
          +------------------------------------------------------------------------+

The loop runs on the sample instants ``t_k = k dt``; the controller is the discrete realisation
(:func:`foanalysis.approx.discretise.discretisation`, stepped as its python-control state space
``x_{k+1} = A x_k + B e_k``, ``u_k = C x_k + D e_k``), its output held over ``[t_k, t_{k+1})``.  A
held input is a sum of steps, so the plant's output is the superposition

    ``y(t) = sum_j (u_j - u_{j-1}) S(t - t_j)``,   ``S`` the plant's exact step response,

with ``S`` computed once on the sub-grid ``dt/m`` by the exact inverse Laplace transform of
:mod:`foanalysis.time.exact` (de Hoog's for a delay in the denominator): FO plants, delays and
unstable plants alike, and exact at the sample instants up to that transform's error (~1e-12),
where a convolution-quadrature kernel stepped on ``dt/m`` would be O((dt/m)^p) off across the
hold's jumps.  At each ``t_k`` the loop's equation ``u_k = C x_k + D (r_k - y_k)`` with
``y_k = past_k + S(0) u_k`` is solved exactly (``S(0) = P(inf)``).  Between the samples the output
is the same superposition on the sub-grid (one FFT convolution).

The continuous design's loop is :func:`foanalysis.time.loop.simulate_loop` (Lubich's BDF2 on the
sub-grid) with the exact FO controller.

Margins of the sampled loop are those of ``L = C_d(z) P_zoh(z)`` on ``z = e^{j w dt}``,
``0 < w < pi/dt``, with the ZOH equivalent of the plant by Poisson's summation

    ``P_zoh(e^{j w dt}) = (1 - e^{-j w dt}) sum_{|k| <= K} P(j w_k) / (j w_k dt) + (P(inf)/2)(1 - e^{-j w dt})``,
    ``w_k = w + 2 pi k / dt``

(the last term: the mid-value the sum takes at a biproper plant's jump at the sample instant).
``K = 0`` is the standard ZOH model ``C_d (1 - e^{-j w dt})/(j w dt) P(j w)`` (the hold's lag
``w dt/2`` and droop, no aliases); the default ``K = 200`` is exact up to ``O(K^-r)``, ``r`` the
plant's relative degree (python-control's ``sample_system(P, dt, "zoh")`` to 1e-7 for ``r = 2``, 1e-3
for ``r = 1``; tests).  Crossovers are bracketed on a log grid and refined by Brent's method, with
python-control's conventions (:mod:`foanalysis.analysis.margins`).  The continuous margins are
:func:`foanalysis.analysis.margins.stability_margins` of ``C P``.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, check_int, check_positive

__all__ = ["SampledLoopCheck", "verify_sampled", "zoh_margins"]


@dataclass
class SampledLoopCheck:
    """Result of :func:`verify_sampled`: the sampled loop against the continuous design.

    Attributes
    ----------
    discrete : DiscreteApproximation
        The controller's realisation.
    plant : FOTF
    dt : float
        Sample time, s.
    substeps : int
        ``m``: sub-steps per sample of the plant's output between the samples.
    t, y, u : ndarray
        Sample instants, the plant's output at them, the held controller output.
    t_fine, y_fine : ndarray
        The sub-grid ``dt/m`` and the plant's output on it (the hold's ripple included).
    y_continuous : ndarray
        The continuous design's loop on ``t_fine``.
    step_info, step_info_continuous : dict
        python-control's step characteristics (:func:`foanalysis.design.indices.step_info`) of
        ``y_fine`` and of ``y_continuous``.
    margins, margins_continuous : dict
        ``{"gain_margin", "phase_margin_deg", "gain_crossover", "phase_crossover"}`` of the sampled
        loop ``C_d(z) P_zoh(z)`` (module docstring) and of the continuous loop.
    max_deviation : float
        ``max |y_fine - y_continuous|``.
    notes : dict
        How each number was obtained.
    """

    discrete: object
    plant: object
    dt: float
    substeps: int
    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    t_fine: np.ndarray
    y_fine: np.ndarray
    y_continuous: np.ndarray
    step_info: dict
    step_info_continuous: dict
    margins: dict
    margins_continuous: dict
    max_deviation: float
    notes: dict = field(default_factory=dict)

    def __iter__(self):
        yield self.t
        yield self.y

    def as_dict(self):
        """The numbers (no signals): JSON-ready after :func:`foanalysis.jsonable.to_jsonable`."""
        return {"dt": self.dt, "substeps": self.substeps, "controller": str(self.discrete.system),
                "method": self.discrete.method, "order": self.discrete.order, "plant": str(self.plant),
                "sampled": {"step_info": dict(self.step_info), "margins": dict(self.margins)},
                "continuous": {"step_info": dict(self.step_info_continuous), "margins": dict(self.margins_continuous)},
                "max_deviation": self.max_deviation, "notes": dict(self.notes)}


def _step_response(P, t):
    from ..time.delayed import dehoog_response
    from ..time.exact import exact_response

    y, _ = dehoog_response(P, t, "step") if P.den.has_delay else exact_response(P, t, "step")
    return np.asarray(y, dtype=float)


def _crossings(fun, lo, hi, per_decade=200):
    """Roots of ``fun(log w)`` on ``[lo, hi]``: sign changes on a log grid refined by Brent's method."""
    from scipy.optimize import brentq

    x = np.linspace(math.log(lo), math.log(hi), max(400, int(per_decade * math.log10(hi / lo))))
    v = fun(x)
    out = []
    for i in np.flatnonzero(np.isfinite(v[:-1]) & np.isfinite(v[1:]) & (np.sign(v[:-1]) * np.sign(v[1:]) < 0)):
        out.append(math.exp(brentq(lambda s: float(fun(np.array([s]))[0]), x[i], x[i + 1], xtol=1e-14)))
    return np.array(out)


def zoh_margins(response, lo, hi, nyquist=None):
    """Gain and phase margins of a loop given by its frequency response, python-control's choices.

    Parameters
    ----------
    response : callable
        ``L(omega)`` for an array of frequencies (rad/s).
    lo, hi : float
        Search range, rad/s, ``0 < lo < hi``.
    nyquist : float, optional
        The Nyquist frequency of a discrete loop, where ``L`` is real: a phase crossover when
        ``L`` is negative there (python-control counts it too).

    Returns
    -------
    dict
        ``gain_margin`` (closest to 1 in log; inf without a phase crossover), ``phase_margin_deg``
        (smallest magnitude; inf without a gain crossover), ``gain_crossover``, ``phase_crossover``
        (None without one).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        wgc = _crossings(lambda x: np.log(np.abs(response(np.exp(x)))), lo, hi)
        wpc = _crossings(lambda x: np.imag(response(np.exp(x))) / np.abs(response(np.exp(x))), lo, hi)
    if wpc.size:
        wpc = wpc[np.real(response(wpc)) < 0]
    if nyquist is not None and np.real(response(np.array([nyquist]))[0]) < 0:
        wpc = np.concatenate((wpc, [nyquist]))
    out = {"gain_margin": math.inf, "phase_margin_deg": math.inf, "gain_crossover": None, "phase_crossover": None}
    if wpc.size:
        gms = 1.0 / np.abs(np.real(response(wpc)))  # real at a crossover (and at Nyquist, up to the truncation)
        i = int(np.argmin(np.abs(np.log(gms))))
        out["gain_margin"], out["phase_crossover"] = float(gms[i]), float(wpc[i])
    if wgc.size:
        pms = np.remainder(np.degrees(np.angle(response(wgc))), 360.0) - 180.0
        i = int(np.argmin(np.abs(pms)))
        out["phase_margin_deg"], out["gain_crossover"] = float(pms[i]), float(wgc[i])
    return out


def _horizon(margins_c, t):
    if t is not None:
        return check_positive("t", t)
    wc = margins_c.get("gain_crossover")
    return 20.0 / wc if wc else 20.0


def verify_sampled(controller, plant, dt=None, method="oustaloup-bilinear", order=5, band=None, t=None,
                   substeps=10, rolloff=None, prewarp=None, memory=None, aliases=200):
    """The discrete controller with the continuous plant through a ZOH, against the continuous design.

    Parameters
    ----------
    controller : FOTF, str or DiscreteApproximation
        The FO controller (discretised here with ``dt``, ``method``, ``order``, ``band``,
        ``rolloff``, ``prewarp``, ``memory``), or a realisation already made (its ``dt`` is used).
    plant : FOTF, str or python-control system
        The continuous plant, proper; FO and delays allowed.
    dt : float
        Sample time, s (not needed with a DiscreteApproximation).
    method, order, band, rolloff, prewarp, memory
        As :func:`foanalysis.approx.discretise.discretisation`.
    t : float, optional
        Horizon, s (default ``20 / w_gc`` of the continuous loop, 20 s without a crossover).
    substeps : int
        ``m``: sub-steps per sample for the output between the samples and the continuous loop,
        1..100.
    aliases : int
        ``K``: the aliases ``|k| <= K`` of the sampled plant's frequency response in the margins
        (module docstring), 0..2000; 0 is the plain ZOH model.

    Returns
    -------
    SampledLoopCheck

    Raises
    ------
    ParameterError
        A bad block, dt, horizon (more than 20000 samples, 200000 sub-grid points, or fewer than 2
        samples), an improper plant, or the loop's equation without a solution (``1 + D S(0) = 0``).

    Warns
    -----
    StabilityWarning
        When the sampled loop's gain margin is below 1 or its phase margin negative.

    Examples
    --------
    >>> chk = verify_sampled("1 + 0.5s^-0.5", "1/(s + 1)", 0.05, band=(0.01, 20), t=10)
    >>> bool(chk.max_deviation < 0.05)
    True
    """
    import warnings

    from ..analysis.margins import stability_margins
    from ..approx.discretise import DiscreteApproximation, discretisation
    from ..systems.fotf import as_fotf
    from ..time.loop import simulate_loop
    from .indices import step_info

    if isinstance(controller, DiscreteApproximation):
        d = controller
    else:
        if dt is None:
            raise ParameterError("dt (the sample time, s) is needed to discretise the controller")
        d = discretisation(controller, dt, method, order=order, band=band, prewarp=prewarp, rolloff=rolloff,
                           memory=memory)
    dt, C = d.dt, d.system
    P = as_fotf(plant, "plant")
    if P.relative_degree < 0:
        raise ParameterError(f"plant {P} is improper (relative degree {float(P.relative_degree):g} < 0): a plant "
                             "must be causal (proper)")
    m = check_int("substeps", substeps, lo=1, hi=100)
    aliases = check_int("aliases", aliases, lo=0, hi=2000)
    mc = stability_margins(C * P)
    margins_c = {"gain_margin": mc.gain_margin, "phase_margin_deg": mc.phase_margin_deg,
                 "gain_crossover": mc.gain_crossover, "phase_crossover": mc.phase_crossover}
    T = _horizon(margins_c, t)
    n = int(math.floor(T / dt + 1e-9)) + 1
    if not 2 <= n <= 20_000:
        raise ParameterError(f"t = {T:g} s at dt = {dt:g} s gives {n} samples: the check takes 2..20000 "
                             "(shorten t or lengthen dt)")
    if (n - 1) * m + 1 > 200_000:
        raise ParameterError(f"t = {T:g} s at dt = {dt:g} s with substeps = {m} gives {(n - 1) * m + 1} points on "
                             "the sub-grid, above 200000: shorten t or take fewer substeps")
    h = dt / m
    t_fine = np.arange((n - 1) * m + 1) * h
    S = _step_response(P, t_fine)
    S_samples = S[::m]  # S(j dt), j = 0..n-1
    sys = d.sys
    A, B, Cm, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    x = np.zeros(A.shape[0])
    d0, s0 = float(D[0, 0]), float(S_samples[0])
    if 1.0 + d0 * s0 == 0.0:
        raise ParameterError(f"the sampled loop has no solution: 1 + C_d(inf) P(inf) = 0 (C_d(inf) = {d0:g}, "
                             f"P(inf) = {s0:g})")
    r = 1.0
    u = np.zeros(n)
    y = np.zeros(n)
    du = np.zeros(n)
    rev = S_samples[::-1]
    for k in range(n):
        # y_k = sum_{j<k} du_j S((k-j) dt) + S(0) (u_k - u_{k-1})
        past = float(du[:k] @ rev[n - 1 - k: n - 1]) if k else 0.0
        past -= s0 * (u[k - 1] if k else 0.0)
        cx = float(Cm[0] @ x) if x.size else 0.0
        u[k] = (cx + d0 * (r - past)) / (1.0 + d0 * s0)
        y[k] = past + s0 * u[k]
        e = r - y[k]
        if x.size:
            x = A @ x + B[:, 0] * e
        du[k] = u[k] - (u[k - 1] if k else 0.0)
        if not (math.isfinite(u[k]) and math.isfinite(y[k])):
            raise ParameterError(f"the sampled loop leaves the float range at t = {k * dt:g} s (it is unstable "
                                 "at this sample time and order): shorten t, or take a smaller dt")
    from scipy.signal import fftconvolve

    up = np.zeros(t_fine.size)
    up[::m] = du
    y_fine = fftconvolve(up, S)[: t_fine.size]
    y_fine[::m] = y  # the exact sums at the samples (the FFT's round-off stays between them)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a long horizon's accuracy note: the comparison states its scheme
        cont = simulate_loop(C, P, t_fine, method="lubich2", estimate=False)
    yc = np.asarray(cont.y, dtype=float)
    nyq = math.pi / dt

    k = np.arange(-aliases, aliases + 1)
    jump = float(S[0]) if P.delay == 0 else 0.0  # a biproper plant's step jumps at the sample instant

    def loop(w):
        w = np.asarray(w, dtype=float)
        wk = w[:, None] + (2.0 * math.pi / dt) * k[None, :]
        pk = P.freqresp(np.abs(wk).ravel()).reshape(wk.shape)
        pk = np.where(wk < 0, np.conj(pk), pk)  # P(-j w) = conj P(j w): a real system
        back = 1.0 - np.exp(-1j * w * dt)
        with np.errstate(divide="ignore", invalid="ignore"):
            pd = back * np.sum(pk / (1j * wk * dt), axis=1) + 0.5 * jump * back
        return d.response(w) * pd

    lo = min(mc.omega_range[0], d.band[0] / 10.0)
    margins = zoh_margins(loop, lo, 0.999 * nyq, nyquist=nyq)
    if margins["gain_margin"] < 1.0 or margins["phase_margin_deg"] < 0.0:
        from ..errors import StabilityWarning

        warnings.warn(f"the sampled loop at dt = {dt:g} s has gain margin {margins['gain_margin']:.4g} "
                      f"and phase margin {margins['phase_margin_deg']:.4g} deg: the sampled loop is likely unstable "
                      "(take a smaller dt or another order)", StabilityWarning, stacklevel=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        info = step_info((t_fine, y_fine))
        info_c = step_info((t_fine, yc))
    notes = {"sampled_output": "superposition of the plant's exact step response (time.exact) at each held step, "
                               f"on dt/{m}",
             "continuous_loop": f"simulate_loop, lubich2 on dt/{m}, exact FO controller",
             "margins": f"L = C_d(z) P_zoh(z) below Nyquist, P_zoh by Poisson's sum over {aliases} aliases each side",
             "margins_continuous": "stability_margins(C P)"}
    return SampledLoopCheck(d, P, dt, m, t_fine[::m], y, u, t_fine, y_fine, yc, info, info_c, margins, margins_c,
                            float(np.max(np.abs(y_fine - yc))), notes)
