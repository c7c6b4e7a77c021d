"""Bode and Nyquist data of any FO system: exact response, continuous phase, approximation errors.

Result objects only (plain arrays); :mod:`foanalysis.plotting.systems` draws them.
"""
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
        Approximations to compare; a delay is approximated by Pade(5), and an approximation that
        cannot be built (an improper system, no fractional order) is left out with a note.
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


# The Nyquist data lived here first; their own module since issue 28 (the indented contour).
from .nyquist import NyquistResponse, nyquist_response  # noqa: E402  (re-exported)
