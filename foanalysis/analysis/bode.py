"""Bode and Nyquist data of any FO system: exact response, continuous phase, approximation errors.

Result objects only (plain arrays); :mod:`foanalysis.plotting.systems` draws them.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from ..approx.oustaloup import DEFAULT_BAND, DEFAULT_ORDER

__all__ = ["SystemBode", "system_bode", "NyquistResponse", "nyquist_response"]


@dataclass
class SystemBode:
    """Exact ``G(j w)`` of one system, and optionally its Oustaloup-type approximations.

    Attributes
    ----------
    system : FOTF
    omega : ndarray
        rad/s, increasing.
    response : ndarray of complex
    mag_db, phase_deg : ndarray
        ``20 log10 |G|`` and the continuous phase (deg), anchored at the low-frequency asymptote.
    approximations : dict
        ``{method: {"mag_db", "phase_deg", "mag_err_db", "phase_err_deg", "max_mag_err_db",
        "max_phase_err_deg", "band", "order"}}``.
    notes : list of str
    """

    system: object
    omega: np.ndarray
    response: np.ndarray
    mag_db: np.ndarray
    phase_deg: np.ndarray
    approximations: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def as_dict(self):
        """The ``foanalysis bode SYSTEM --json`` document."""
        return {
            "system": str(self.system),
            "omega": self.omega.tolist(),
            "mag_db": self.mag_db.tolist(),
            "phase_deg": self.phase_deg.tolist(),
            "re": self.response.real.tolist(),
            "im": self.response.imag.tolist(),
            "approximations": {k: {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in v.items()}
                               for k, v in self.approximations.items()},
            "notes": list(self.notes),
            "units": {"omega": "rad/s", "mag": "dB", "phase": "deg (continuous)"},
        }

    def plot(self, **kw):
        """Draw magnitude and phase (:func:`foanalysis.plotting.systems.plot_system_bode`).

        Parameters
        ----------
        **kw
            Passed on to :func:`~foanalysis.plotting.systems.plot_system_bode` (``fig=``).
        """
        from ..plotting.systems import plot_system_bode

        return plot_system_bode(self, **kw)


def system_bode(g, omega, approximations=(), band=DEFAULT_BAND, order=DEFAULT_ORDER):
    """Exact Bode data of ``g`` on ``omega`` and the errors of the named approximations.

    Parameters
    ----------
    g : FOTF or str
    omega : array_like
        Frequencies, rad/s (> 0).
    approximations : sequence of {"oustaloup", "refined_oustaloup"}
        Approximations to compare (skipped with a note when the system has delays or is
        improper, or has no fractional order).
    band, order
        Filter band (rad/s) and N.
    """
    from ..errors import ParameterError
    from ..approx.realise import approximate
    from ..systems.fotf import as_fotf
    from ..systems.frequency import check_omega

    g = as_fotf(g)
    w = np.sort(check_omega(omega))
    resp = g.freqresp(w)
    with np.errstate(divide="ignore"):
        mag = 20 * np.log10(np.abs(resp))
    out = SystemBode(g, w, resp, mag, g.phase(w))
    for method in approximations:
        try:
            ap = approximate(g, method=method, band=band, order=order,
                             pade=None if g.delay == 0 else 5)
        except ParameterError as exc:
            out.notes.append(f"{method} left out: {exc}")
            continue
        err = ap.error(w)
        am = ap.response(w)
        out.approximations[method] = {
            "mag_db": 20 * np.log10(np.abs(am)), "phase_deg": out.phase_deg + err["phase_deg"],
            "mag_err_db": err["mag_db"], "phase_err_deg": err["phase_deg"],
            "max_mag_err_db": err["max_mag_db"], "max_phase_err_deg": err["max_phase_deg"],
            "band": list(band), "order": int(order), "states": int(ap.ss.nstates),
            "pade_order": None if g.delay == 0 else 5,
        }
    return out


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
        The net number of clockwise turns of ``L(j w)`` around -1 over ``-inf < w < inf``
        measured on the grid (None when the curve passes through -1 or ``L`` has a pole on the
        axis, where the plain curve does not close).
    """

    system: object
    omega: np.ndarray
    response: np.ndarray
    encirclements: object

    def as_dict(self):
        return {"system": str(self.system), "omega": self.omega.tolist(), "re": self.response.real.tolist(),
                "im": self.response.imag.tolist(), "encirclements_clockwise": self.encirclements}

    def plot(self, **kw):
        """Draw the Nyquist curve (:func:`foanalysis.plotting.systems.plot_nyquist`).

        Parameters
        ----------
        **kw
            Passed on to :func:`~foanalysis.plotting.systems.plot_nyquist` (``ax=``).
        """
        from ..plotting.systems import plot_nyquist

        return plot_nyquist(self, **kw)


def nyquist_response(g, omega=None, points=2000):
    """Nyquist data of the open loop ``g`` on ``omega`` (default: its corners widened by 3 decades).

    Parameters
    ----------
    g : FOTF, str or python-control system
        The open loop.
    omega : array_like, optional
        Frequencies in rad/s (> 0); default: ``points`` log-spaced over the corners of ``g``
        widened by 3 decades.
    points : int
        Grid size when ``omega`` is omitted, 10 to 1 000 000.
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
    enc = None
    d = 1.0 + L
    if np.all(np.isfinite(L)) and np.min(np.abs(d)) > 1e-9 and g.relative_degree >= 0 and abs(g.dcgain()) < math.inf:
        # arg(1 + L) over w > 0, doubled by conjugate symmetry; the ends close through the limits
        turn = float(np.sum(np.angle(d[1:] / d[:-1])))
        enc = int(round(-2 * turn / (2 * math.pi)))
    return NyquistResponse(g, w, L, enc)
