"""Discrete-time realisations of FO systems at a sample time ``dt``, kept as zeros/poles/gain.

Two families (Chen & Moore 2002; Al-Alaoui 1993; Vinagre et al. 2000):

* **indirect**: the continuous Oustaloup (or refined) realisation of :func:`.realise.approximate`,
  each zero and pole mapped on its own, so no polynomial of high degree is formed:

  - ``"oustaloup-bilinear"``: ``s = c (z - 1)/(z + 1)``, ``c = w0 / tan(w0 dt / 2)`` (pre-warped at
    ``prewarp = w0``; ``c = 2/dt`` without), a root ``r`` goes to ``(c + r)/(c - r)``, each pole in
    excess of the zeros brings a zero at ``z = -1``;
  - ``"oustaloup-matched"``: ``r -> exp(r dt)`` (FOMCON's ``doustafod``), excess poles give zeros
    at ``z = -1``, the gain matched at the band's geometric centre;
  - ``"zoh"``: the zero-order-hold equivalent ``(1 - z^-1) Z{G_a(s)/s}`` of the realisation ``G_a``,
    by ``control.sample_system(..., "zoh")`` (a matrix exponential) of its balanced state space of
    second-order sections (the hold of a cascade is not the cascade of the holds, so the sections
    are sampled as one system); the poles are ``exp(p dt)`` exactly, the zeros those of the sampled
    state space, the gain matched at the band's centre.  The hold's half-sample delay
    ``exp(-j w dt/2)`` is part of the reported error (it is what a ZOH controller does).

* **direct**: each ``s^a = s^n s^f`` (``n = floor a``) replaced by a generating function
  ``w(z^-1)^a`` with ``x = z^-1``: Tustin ``w = (2/dt)(1 - x)/(1 + x)``, Al-Alaoui
  ``w = (8/(7 dt))(1 - x)/(1 + x/7)``, backward Euler ``w = (1 - x)/dt``.  The integer power is
  exact; the fractional one is either the ``[order/order]`` Pade approximant of
  ``((1 - x)/(1 + a x))^f`` (``"tustin-cfe"``, ``"al-alaoui-cfe"``: the convergent of the
  continued-fraction expansion of Chen & Moore, equal to the diagonal Pade approximant), or its
  power series truncated after ``x^order`` (``"tustin-pse"``, ``"euler-pse"``: FIR; for Euler the
  Grunwald-Letnikov weights ``(-1)^k C(f, k)``).

* **FIR** (short-memory principle, :mod:`.fir`): each whole ``s^a`` (integer part included) replaced
  by the first ``memory`` weights of ``(1 - x)^a / dt^a`` (``"gl-fir"``, Grunwald-Letnikov) or of
  Lubich's BDF2 ``((3/2)(1 - x)(1 - x/3))^a / dt^a`` (``"lubich-fir"``); ``order`` is not used.  A
  system ``N/D`` with a monomial ``D`` (an FOPID) is then one FIR of ``memory`` taps; otherwise the
  ratio of the two truncated series (IIR, its stability checked).  Its response is evaluated on the
  series themselves (``.series``), not on the roots.

The response is evaluated in product form on ``z = exp(j w dt)`` and compared with the exact
``G(j w)`` (the ``G(e^{j w dt})``-aligned continuous response), in dB and degrees, over the band.
``control.sample_system`` on the multiplied-out transfer function of the same Oustaloup filter is
the baseline this module replaces (tests: 20-40 dB off at order 5 on five decades).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_int, check_positive
from .defaults import DEFAULT_BAND, DEFAULT_ORDER
from .fir import DEFAULT_MEMORY
from .zmaps import FIR_METHODS as _FIR
from .zmaps import direct_zpk, generating_pade, generating_series, indirect_zpk

__all__ = ["DiscreteApproximation", "discretise", "discretisation", "generating_series", "generating_pade",
           "DISCRETE_METHODS"]

DISCRETE_METHODS = ("oustaloup-bilinear", "oustaloup-matched", "zoh", "tustin-cfe", "al-alaoui-cfe", "tustin-pse",
                    "euler-pse", "gl-fir", "lubich-fir")


def _check_dt_band(dt, band):
    dt = check_positive("dt", dt)
    nyquist = math.pi / dt
    if band is None:
        band = (DEFAULT_BAND[0], min(DEFAULT_BAND[1], 0.5 * nyquist))
    from .oustaloup import check_band

    wb, wh = check_band(*band)
    if wh >= nyquist:
        raise ParameterError(f"dt = {dt:g} s is too coarse for the band up to {wh:g} rad/s: the Nyquist frequency "
                             f"pi/dt = {nyquist:g} rad/s must lie above it (take dt < {math.pi / wh:g} s or a lower wh)")
    return dt, (wb, wh)



@dataclass
class DiscreteApproximation:
    """A discrete-time realisation of an FO system (:func:`discretisation`).

    Attributes
    ----------
    system : FOTF
        The exact system.
    method : str
    dt : float
        Sample time in s.
    order : int
        Oustaloup ``N`` (indirect) or the CFE/series order per fractional power (direct).
    band : (float, float)
        The band (rad/s) of the filters and of the reported error, below Nyquist ``pi/dt``.
    zeros, poles : ndarray
        In the z-plane.
    gain : float
    prewarp : float or None
        Pre-warping frequency of ``"oustaloup-bilinear"``.
    continuous : Approximation or None
        The continuous realisation behind an indirect method.
    series : (ndarray, ndarray) or None
        Numerator and denominator in ``x = z^-1`` (ascending) of the FIR methods: their truncated
        series, on which :meth:`response` is evaluated.
    memory : int or None
        Taps per power of the FIR methods (the memory length is ``memory * dt`` s).
    sections : {"paired", "split"}
        How :attr:`sos` groups the roots: ``zpk2sos``'s second-order sections (``"paired"``), or
        each real pole in a first-order row (``"split"``, robust in float32 when real poles crowd
        ``z = 1``; :mod:`.precision`).  ``dataclasses.replace(d, sections="split")`` switches.
    """

    system: object
    method: str
    dt: float
    order: int
    band: tuple
    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    prewarp: object = None
    continuous: object = None
    series: object = None
    memory: object = None
    sections: str = "paired"

    @property
    def stable(self):
        """True when every pole lies strictly inside the unit circle."""
        return bool(np.all(np.abs(self.poles) < 1.0))

    @property
    def sos(self):
        """Second-order sections ``[b0, b1, b2, 1, a1, a2]`` per row, as ``scipy.signal.sosfilt`` runs them
        (``.sections``: zpk2sos's pairs, or each real pole in a first-order row)."""
        if self.sections == "split":
            from .precision import split_sections

            return split_sections(self.zeros, self.poles, self.gain)
        from scipy.signal import zpk2sos

        return zpk2sos(self.zeros, self.poles, self.gain)

    @property
    def sys(self):
        """python-control ``StateSpace`` (``dt`` set): the cascade of the second-order sections."""
        import control

        if self.series is not None and np.size(self.series[1]) == 1:
            # an FIR: the shift register of its taps (exact; no roots, no sections)
            taps = np.asarray(self.series[0], dtype=float) / float(self.series[1][0])
            m = taps.size - 1
            if m == 0:
                return control.ss([], [], [], [[taps[0]]], self.dt)
            A = np.eye(m, k=-1)
            B = np.zeros((m, 1))
            B[0, 0] = 1.0
            return control.ss(A, B, taps[1:][None, :], [[taps[0]]], self.dt)
        # a first-order row [b0, b1, 0, 1, a1, 0] is one state, not two with a cancellation at z = 0
        blocks = [control.tf2ss(control.tf(row[:2], row[3:5], self.dt) if row[2] == row[5] == 0 else
                                control.tf(row[:3], row[3:], self.dt)) for row in self.sos]
        out = blocks[0]
        for blk in blocks[1:]:
            out = control.series(out, blk)
        return out

    def response(self, omega):
        """The realisation at ``z = exp(j omega dt)``, in product form.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s.
        """
        z = np.exp(1j * np.asarray(omega, dtype=float) * self.dt)
        if self.series is not None:
            P = np.polynomial.polynomial
            return P.polyval(1.0 / z, self.series[0]) / P.polyval(1.0 / z, self.series[1])
        return self.gain * np.exp(np.sum(np.log(z[:, None] - self.zeros[None, :]), axis=1)
                                  - np.sum(np.log(z[:, None] - self.poles[None, :]), axis=1))

    def precision(self, n_steps=10_000, formats=("float32", "q7.24"), signal="step", seed=0):
        """The sections run in ``formats`` against float64 (:func:`.precision.precision_report`).

        Parameters
        ----------
        n_steps : int
            Samples of the run.
        formats : sequence of str
            ``"float32"``, ``"float64"`` or fixed point ``"qM.N"`` (``M`` integer, ``N`` fraction
            bits; round to nearest, saturate).
        signal : {"step", "noise"} or array_like
            The input.
        seed : int
            Seed of ``"noise"``.

        Returns
        -------
        dict
            ``{fmt: {"max_error", "relative_error", "saturations"}, "peak", "n_steps", "signal"}``.
        """
        from .precision import precision_report

        return precision_report(self.sos, n_steps, formats, signal, seed)

    def error_to_nyquist(self, points=200):
        """:meth:`error` on ``points`` log-spaced frequencies from the band's low edge to 0.99 ``pi/dt``.

        Parameters
        ----------
        points : int
            Number of frequencies, 2..100000.
        """
        n = check_int("points", points, lo=2, hi=100_000)
        return self.error(np.logspace(math.log10(self.band[0]), math.log10(0.99 * math.pi / self.dt), n))

    def verify(self, plant, t=None, substeps=10):
        """This controller in the sampled loop with ``plant`` through a ZOH, against the continuous design.

        :func:`foanalysis.design.sampled_loop.verify_sampled` (step responses, margins).

        Parameters
        ----------
        plant : FOTF, str or python-control system
            The continuous plant, proper.
        t : float, optional
            Horizon in s.
        substeps : int
            Sub-steps per sample of the output between the samples.
        """
        from ..design.sampled_loop import verify_sampled

        return verify_sampled(self, plant, t=t, substeps=substeps)

    def error(self, omega=None):
        """Errors against the exact ``G(j omega)``: ``{"omega", "mag_db", "phase_deg", "max_mag_db", "max_phase_deg"}``.

        Parameters
        ----------
        omega : array_like, optional
            Frequencies in rad/s (default: 200 points log-spaced over the band).
        """
        from ..systems.frequency import check_omega

        w = np.logspace(*np.log10(self.band), 200) if omega is None else check_omega(omega)
        ratio = self.response(w) / self.system.freqresp(w)
        mag = 20 * np.log10(np.abs(ratio))
        ph = np.degrees(np.angle(ratio))
        return {"omega": w, "mag_db": mag, "phase_deg": ph,
                "max_mag_db": float(np.max(np.abs(mag))), "max_phase_deg": float(np.max(np.abs(ph)))}


def discretisation(system, dt, method="oustaloup-bilinear", order=DEFAULT_ORDER, band=None, prewarp=None,
                   rolloff=None, memory=None, sections="paired"):
    """Discrete-time realisation of ``system`` at sample time ``dt`` (module docstring), full result.

    Parameters
    ----------
    system : FOTF or str
        The FO system (an FOPID ``Kp + Ki s^-lam + Kd s^mu`` included).
    dt : float
        Sample time in s, > 0.
    method : str
        One of :data:`DISCRETE_METHODS`.
    order : int
        Oustaloup ``N`` (1..50) for the indirect methods; CFE degree (1..20) or last series power
        (1..1000) per fractional power for the direct ones; not used by the FIR methods.
    band : (float, float), optional
        ``(wb, wh)`` in rad/s, ``wh`` below Nyquist ``pi/dt``; default ``(1e-2, min(1e3, pi/(2 dt)))``.
        The Oustaloup band of the indirect methods, and the band of the reported error.
    prewarp : float, optional
        Pre-warping frequency (rad/s, below Nyquist) of ``"oustaloup-bilinear"``; plain Tustin without.
    rolloff : float, optional
        Corner of the roll-off poles of an improper realisation (indirect methods), as in
        :func:`.realise.approximate`.
    memory : int, optional
        Taps kept per power by ``"gl-fir"`` and ``"lubich-fir"`` (1..100000; default
        :data:`.fir.DEFAULT_MEMORY` = 200): the memory length ``memory * dt`` s of the short-memory
        principle.  The other methods refuse it.
    sections : {"paired", "split"}
        The grouping of :attr:`DiscreteApproximation.sos` (``"split"``: real poles in first-order
        rows, for float32 and fixed point; :mod:`.precision`).

    Returns
    -------
    DiscreteApproximation

    Raises
    ------
    ParameterError
        On a bad method, order, dt, a band reaching Nyquist, a delay, or an improper realisation
        without ``rolloff`` (indirect methods).

    Warns
    -----
    StabilityWarning
        When a pole of the realisation lies on or outside the unit circle (``.stable`` is False).

    Examples
    --------
    >>> from foanalysis.systems import fotf
    >>> d = discretisation(fotf("s^0.5"), 0.01, order=5, band=(0.1, 100))
    >>> d.stable, bool(d.error()["max_mag_db"] < 1.5)
    (True, True)
    """
    from ..systems.fotf import as_fotf

    g = as_fotf(system)
    if method not in DISCRETE_METHODS:
        raise ParameterError(f"method must be one of {', '.join(DISCRETE_METHODS)}, got {method!r}")
    dt, band = _check_dt_band(dt, band)
    if g.delay != 0 or g.den.has_delay:
        raise ParameterError(f"{g} has a delay: discretise the delay-free part and add z^-k for the delay")
    if g.is_zero:
        raise ParameterError("the zero system needs no discretisation")
    from .precision import SECTION_FORMS

    if sections not in SECTION_FORMS:
        raise ParameterError(f"sections must be one of {', '.join(SECTION_FORMS)}, got {sections!r}")
    if memory is not None and method not in _FIR:
        raise ParameterError(f"memory is the FIR length of {' and '.join(_FIR)}, not a setting of {method}")
    series = None
    if method.startswith("oustaloup") or method == "zoh":
        order = check_int("order", order, lo=1, hi=50)
        if prewarp is not None:
            prewarp = check_positive("prewarp", prewarp)
            if prewarp >= math.pi / dt:
                raise ParameterError(f"prewarp must lie below Nyquist pi/dt = {math.pi / dt:g} rad/s, got {prewarp:g}")
        z, p, k, ap = indirect_zpk(g, dt, method, band, order, prewarp, rolloff)
    elif method in _FIR:
        memory = check_int("memory", DEFAULT_MEMORY if memory is None else memory, lo=1, hi=100_000)
        z, p, k, series = direct_zpk(g, dt, method, band, order, memory)
        ap = None
    else:
        order = check_int("order", order, lo=1, hi=20 if method.endswith("cfe") else 1000)
        z, p, k, _ = direct_zpk(g, dt, method, band, order)
        ap = None
    out = DiscreteApproximation(g, method, dt, order, band, z, p, k, prewarp, ap, series, memory, sections)
    if not out.stable:
        import warnings

        from ..errors import StabilityWarning

        warnings.warn(f"the {method} realisation of {g} at order {order} is unstable (max |pole| = "
                      f"{float(np.max(np.abs(p))):.6g} >= 1): take another method or order", StabilityWarning,
                      stacklevel=2)
    return out


def discretise(system, dt, method="oustaloup-bilinear", order=DEFAULT_ORDER, band=None, prewarp=None, rolloff=None,
               memory=None):
    """Discrete-time python-control ``StateSpace`` (``dt`` set) of ``system``: :func:`discretisation`'s ``.sys``.

    Parameters
    ----------
    system : FOTF or str
        The FO system.
    dt : float
        Sample time in s.
    method : str
        One of :data:`DISCRETE_METHODS`.
    order : int
        Filter / expansion order.
    band : (float, float), optional
        Band in rad/s below Nyquist.
    prewarp : float, optional
        Pre-warping frequency of ``"oustaloup-bilinear"``.
    rolloff : float, optional
        Corner of the roll-off poles of an improper realisation.
    memory : int, optional
        Taps per power of the FIR methods.
    """
    return discretisation(system, dt, method, order, band, prewarp, rolloff, memory).sys
