"""Nyquist data of an FO open loop and the encirclements of -1 on the indented contour.

The contour runs up the imaginary axis and closes through the right half-plane, on the principal
sheet ``|arg s| < pi``.  A pole of ``L`` at ``s = 0`` (an integer or FO integrator,
``L ~ K s^-a`` with ``a > 0``) is passed on a small half-circle ``s = eps e^{i theta}``,
``theta: -pi/2 -> pi/2``, which ``L`` maps to an arc at infinity turning clockwise by ``a pi``
(from ``arg K + a pi/2`` to ``arg K - a pi/2``).  The change of ``arg (1 + L)`` along the contour
is then ``2 D - a pi``, with ``D`` its change along ``0+ < w < inf`` (the branch ``w < 0`` is the
conjugate and turns alike), and the argument principle gives the clockwise encirclements of -1,
``N = -(2 D - a pi) / (2 pi) = Z - P``: ``Z`` zeros of ``1 + L`` (closed-loop poles) and ``P`` poles
of ``L`` in ``Re s > 0`` on the sheet, the origin excluded.  ``D`` is the phase summed over the
grid, closed at both ends through the exact limits (``arg L(j0+) = arg K - a pi/2`` for an
integrator, ``arg(1 + L(0))`` otherwise; ``arg(1 + L(inf))`` above), which the default grid (the
corners of ``L`` widened by 3 decades) reaches to well within pi.
"""
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["NyquistResponse", "nyquist_response"]


@dataclass
class NyquistResponse:
    """``L(j w)`` for ``w > 0`` (the ``w < 0`` branch is its conjugate) and the encirclements of -1.

    Attributes
    ----------
    system : FOTF
        The open loop ``L``.
    omega : ndarray
        Frequencies, rad/s, increasing.
    response : ndarray of complex
        ``L(j omega)``.
    encirclements : int or None
        The net number of clockwise turns of ``1 + L`` around 0 along the indented contour
        (module docstring).  None when the curve passes through -1, ``L`` has a pole on the
        imaginary axis other than the origin, is improper, or its limits at 0 or infinity are not
        defined (lowest-order terms that cancel, a delayed feedthrough).
    integrator_order : float
        ``a`` of ``L ~ K s^-a`` at ``s = 0`` (0: no pole at the origin; the closing arc at
        infinity turns by ``a pi``).
    open_loop_unstable : int or None
        ``P``: poles of ``L`` in ``Re s >= 0`` on the principal sheet, the origin excluded.
    closed_loop_unstable : int or None
        ``Z = N + P``: zeros of ``1 + L`` in ``Re s >= 0`` (0: the closed loop is stable).
    """

    system: object
    omega: np.ndarray
    response: np.ndarray
    encirclements: object
    integrator_order: float = 0.0
    open_loop_unstable: object = None
    closed_loop_unstable: object = None

    def as_dict(self):
        return {"system": str(self.system), "omega": self.omega.tolist(), "re": self.response.real.tolist(),
                "im": self.response.imag.tolist(), "encirclements_clockwise": self.encirclements,
                "integrator_order": self.integrator_order, "open_loop_unstable_poles": self.open_loop_unstable,
                "closed_loop_unstable_poles": self.closed_loop_unstable}

    def plot(self, **kw):
        """Draw the Nyquist curve (:func:`foanalysis.plotting.systems.plot_nyquist`).

        Parameters
        ----------
        **kw
            Passed on to :func:`~foanalysis.plotting.systems.plot_nyquist` (``ax=``).
        """
        from ..plotting.systems import plot_nyquist

        return plot_nyquist(self, **kw)


def _low(p):
    """Lowest order of a quasi-polynomial and the sum of its coefficients there (delays -> 1)."""
    a0 = min(p.orders)
    return a0, sum(c for a, _, c in p.terms if a == a0)


def _limits(g):
    """``(a, arg at w -> 0+, arg at w -> inf)`` of ``1 + L``, or None where a limit is undefined."""
    an, cn = _low(g.num)
    ad, cd = _low(g.den)
    if cn == 0.0 or cd == 0.0:
        return None
    a = float(ad - an)
    k = cn / cd
    if a > 0:
        low = math.atan2(0.0, k) - a * math.pi / 2  # arg L(j0+): |L| -> inf dominates the 1
    elif a == 0:
        if k == -1.0:
            return None
        low = math.atan2(0.0, 1.0 + k)
    else:
        low = 0.0
    if g.relative_degree > 0:
        high = 0.0
    else:  # proper: L(inf) = ratio of the top terms, defined only without delays there
        top_n = [(L, c) for o, L, c in g.num.terms if o == g.num.degree]
        top_d = [(L, c) for o, L, c in g.den.terms if o == g.den.degree]
        if any(L != 0 for L, _ in top_n + top_d):
            return None
        l_inf = sum(c for _, c in top_n) / sum(c for _, c in top_d)
        if l_inf == -1.0:
            return None
        high = math.atan2(0.0, 1.0 + l_inf)
    return a, low, high


def _open_loop_unstable(g, a_den):
    """Poles of ``L`` in ``Re s >= 0`` off the origin: the denominator with ``s^a_den`` divided out."""
    from ..errors import ParameterError
    from ..systems.fotf import FOTF
    from ..systems.quasipoly import QuasiPoly

    den = QuasiPoly.from_terms([(o - a_den, L, c) for o, L, c in g.den.terms])
    try:
        return FOTF.from_quasipolys(QuasiPoly.from_terms([(0, 0, 1.0)]), den).stability().n_unstable
    except ParameterError:
        return None


def nyquist_response(g, omega=None, points=2000):
    """Nyquist data of the open loop ``g`` on ``omega`` (default: its corners widened by 3 decades).

    Parameters
    ----------
    g : FOTF, str or python-control system
        The open loop.
    omega : array_like, optional
        Frequencies in rad/s (> 0); default: ``points`` log-spaced over the corners of ``g``
        widened by 3 decades.  A narrower grid must still reach the asymptotes within pi of
        phase at both ends for the count to hold.
    points : int
        Grid size when ``omega`` is omitted, 10 to 1 000 000.

    Returns
    -------
    NyquistResponse

    Examples
    --------
    >>> r = nyquist_response("2/(s^1.5*(s+1))")   # type-1.5 loop: the closing arc turns 1.5 pi
    >>> r.integrator_order, r.encirclements, r.closed_loop_unstable
    (1.5, 2, 2)
    """
    from ..errors import check_int
    from ..systems.fotf import as_fotf
    from ..systems.frequency import check_omega, default_range

    g = as_fotf(g)
    if omega is None:
        points = check_int("points", points, lo=10, hi=1_000_000)
        lo, hi = default_range(g)
        omega = np.logspace(math.log10(lo), math.log10(hi), points)
    w = np.sort(check_omega(omega))
    L = g.freqresp(w)
    out = NyquistResponse(g, w, L, None)
    d = 1.0 + L
    if g.is_zero or not (np.all(np.isfinite(L)) and np.min(np.abs(d)) > 1e-9 and g.relative_degree >= 0):
        return out
    lim = _limits(g)
    if lim is None:
        return out
    a, low, high = lim
    out.integrator_order = max(a, 0.0)
    phase = np.angle(d)
    turn = (math.remainder(float(phase[0]) - low, 2 * math.pi) + float(np.sum(np.angle(d[1:] / d[:-1])))
            + math.remainder(high - float(phase[-1]), 2 * math.pi))
    count = -(2 * turn - max(a, 0.0) * math.pi) / (2 * math.pi)
    if abs(count - round(count)) > 0.05:  # the grid missed a turn or the ends are not asymptotic
        return out
    out.encirclements = int(round(count))
    p = _open_loop_unstable(g, _low(g.den)[0])
    if p is not None:
        out.open_loop_unstable = int(p)
        out.closed_loop_unstable = out.encirclements + int(p)
    return out
