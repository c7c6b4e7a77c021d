"""FO impedance and admittance (eq. 6, 8), their integer-order approximations (eq. 9, 10, Oustaloup).

Conventions
-----------
* The impedance maps position to force, ``F = Z(s) X`` (position-based impedance control,
  Sec. 2.2): ``Z(s) = m_d s^alpha + b_d (s + rho)`` (eq. 6) with a constant compensation ``rho``;
  the admittance is ``Y = 1/Z``.  Frequency responses are on the principal branch
  ``(j w)^alpha = w^alpha e^{j alpha pi / 2}``.
* Because ``Z`` maps position to force, ``Re Z(jw) = k - m w^2`` holds stiffness and inertia and
  ``Im Z(jw) = b w`` holds damping.  Eq. 8 expands ``Z(jw)`` correctly, but the paper's reading of it
  swaps the roles: it calls ``m_d w^alpha sin(alpha pi/2)`` the effective mass and
  ``m_d w^alpha cos(alpha pi/2) + b_d (jw + rho)`` the effective damping.  Dimensionally and in the
  limits (``alpha -> 2``: pure mass ``m_d``; ``alpha -> 1``: pure damping ``m_d``) the correct
  quantities are :func:`effective_mass` ``= -m_d w^(alpha-2) cos(alpha pi/2)`` [kg] and
  :func:`effective_damping` ``= b_d + m_d w^(alpha-1) sin(alpha pi/2)`` [N s/m].  The unit of
  ``m_d`` is N s^alpha / m.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..deprecation import oustaloup_settings
from ..errors import ParameterError, check_array, check_range
from ..approx.oustaloup import DEFAULT_BAND, DEFAULT_ORDER, oustaloup_zpk, refined_oustaloup_zpk, zpk_response
from .params import ImpedanceParams
from ..systems.frequency import check_omega

__all__ = [
    "fo_impedance_system",
    "fo_admittance_system",
    "contact_loop",
    "fo_impedance",
    "fo_admittance",
    "fo_impedance_response",
    "fo_admittance_response",
    "effective_mass",
    "effective_damping",
    "effective_stiffness",
    "paper_effective_mass",
    "paper_effective_damping",
    "beta_mapped_admittance",
    "eq10_admittance",
    "io_admittance",
    "ApproximateAdmittance",
    "approximate_admittance",
]


def _params(params):
    if params is None:
        return ImpedanceParams()
    if not isinstance(params, ImpedanceParams):
        raise ParameterError(f"params must be an ImpedanceParams (or None for the paper's values), "
                             f"got {type(params).__name__}")
    return params


def _omega(omega, positive=False):
    """``omega`` as a finite real float array of its own shape, or ParameterError naming it.

    ``positive``: frequencies as :func:`~foanalysis.systems.frequency.check_omega` takes them (> 0,
    inside its range: frequency-response data, powers ``w^(alpha-2)``); otherwise any sign (a
    negative frequency gives the conjugate).
    """
    if not positive:
        return check_array("omega", omega)
    return check_omega(omega).reshape(np.shape(omega))


def fo_impedance_system(params=None):
    """The FO impedance ``Z(s) = m_d s^alpha + b_d (s + rho)`` (eq. 6) as an :class:`~foanalysis.systems.FOTF`.

    Position to force; improper (it is an impedance).  Every exact impedance/admittance response of
    the toolkit is evaluated from this one object.

    Paper: eq. 6

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    from ..systems import FOTF

    return FOTF.from_terms(num=_impedance_terms(_params(params)), name="Z_fo")


def _impedance_terms(p):
    """``(coefficient, order)`` terms of ``m_d s^alpha + b_d s + b_d rho`` (eq. 6), for Z and Y."""
    return [(p.m_d, p.alpha), (p.b_d, 1), (p.b_d * p.rho, 0)]


def fo_admittance_system(params=None):
    """The FO admittance ``Y(s) = 1 / (m_d s^alpha + b_d (s + rho))`` (eq. 6) as an FOTF (``"Y_fo"``).

    Paper: eq. 6

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    from ..systems import FOTF

    return FOTF.from_terms(num=[(1.0, 0)], den=_impedance_terms(_params(params)), name="Y_fo")


def contact_loop(params=None, k_e=None):
    """Closed contact loop under ideal position tracking, ``k_e Y / (1 + k_e Y)`` (Sec. 3.3), as an FOTF.

    Force to desired force: ``k_e / (m_d s^alpha + b_d (s + rho) + k_e)``.  Its stability is that of the
    characteristic pseudo-polynomial ``m_d s^alpha + b_d s + b_d rho + k_e`` (Matignon).  ``k_e``
    defaults to the scenario's mean stiffness (:data:`foanalysis.paper.params.PAPER_SCENARIO`, 8000 N/m).

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    k_e : float
        Environment stiffness in N/m, > 0.
    """
    from ..errors import check_positive
    from .params import PAPER_SCENARIO
    from ..systems import feedback

    k_e = check_positive("k_e", PAPER_SCENARIO.k_e if k_e is None else k_e)
    loop = feedback(k_e * fo_admittance_system(params), 1)
    loop.name = "T_contact"
    return loop


def fo_impedance(omega, params=None):
    """Exact ``Z(jw) = m_d (jw)^alpha + b_d (jw + rho)`` (eq. 6, 8) on a grid, vectorised.

    ``omega`` is any finite real array; a negative frequency gives the complex conjugate
    (principal branch, ``Z(-jw) = conj Z(jw)``, as for every real system).

    Paper: eq. 6, eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.

    Raises
    ------
    ParameterError
        On NaN/inf, complex or non-numeric ``omega``.
    """
    return fo_impedance_system(params).freqresp(_omega(omega))


def fo_admittance(omega, params=None):
    """Exact ``Y(jw) = 1 / Z(jw)`` (eq. 6); negative frequencies give the conjugate.

    Paper: eq. 6

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.

    Raises
    ------
    ParameterError
        As :func:`fo_impedance`, and at a zero of ``Z`` (``omega = 0`` with ``rho = 0``: the
        admittance has a pole there).
    """
    w = _omega(omega)
    z = fo_impedance(w, params)
    if np.any(z == 0):
        raise ParameterError(f"omega must avoid the poles of the admittance, got omega = "
                             f"{np.broadcast_to(w, z.shape)[z == 0][:3].tolist()} where Z(jw) = 0 "
                             f"(omega = 0 with rho = {_params(params).rho:g})")
    return fo_admittance_system(params).freqresp(w)


def _frd(values, omega, name):
    import control

    return control.FrequencyResponseData(values, _omega(omega, positive=True), name=name)


def fo_impedance_response(omega, params=None):
    """Exact FO impedance as a named ``control.FrequencyResponseData`` (``"Z_fo"``).

    ``omega`` must be finite frequencies in (0, inf) rad/s (ParameterError otherwise).

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    _omega(omega, positive=True)
    return _frd(fo_impedance(omega, params), omega, "Z_fo")


def fo_admittance_response(omega, params=None):
    """Exact FO admittance as a named ``control.FrequencyResponseData`` (``"Y_fo"``).

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.

    Examples
    --------
    >>> import numpy as np
    >>> Y = fo_admittance_response(np.logspace(-1, 3, 5))
    >>> Y.name
    'Y_fo'

    Raises
    ------
    ParameterError
        If ``omega`` holds NaN, inf, zero or negative frequencies, or is not real numbers.
    """
    _omega(omega, positive=True)
    return _frd(fo_admittance(omega, params), omega, "Y_fo")


def effective_mass(omega, params=None):
    """Frequency-dependent effective mass ``-m_d w^(alpha-2) cos(alpha pi/2)`` in kg.

    From ``Re Z(jw) = -m_eff w^2 + b_d rho`` (eq. 8 read as a position-to-force impedance).
    Equals ``m_d`` at ``alpha = 2`` and 0 at ``alpha = 1``.

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    p = _params(params)
    w = _omega(omega, positive=True)
    return -p.m_d * w ** (p.alpha - 2.0) * math.cos(p.alpha * math.pi / 2.0)


def effective_damping(omega, params=None):
    """Frequency-dependent effective damping ``b_d + m_d w^(alpha-1) sin(alpha pi/2)`` in N s/m.

    From ``Im Z(jw) = b_eff w`` (eq. 8).  Equals ``b_d`` at ``alpha = 2`` and ``b_d + m_d`` at
    ``alpha = 1``.

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    p = _params(params)
    w = _omega(omega, positive=True)
    return p.b_d + p.m_d * w ** (p.alpha - 1.0) * math.sin(p.alpha * math.pi / 2.0)


def effective_stiffness(omega, params=None):
    """Stiffness-like constant term ``b_d rho`` of ``Re Z`` in N/m (independent of w).

    From ``Re Z(jw) = -m_eff w^2 + b_d rho`` (eq. 8, with :func:`effective_mass`).

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.

    Returns
    -------
    ndarray
        ``b_d rho`` at every frequency (the shape of ``omega``).

    Raises
    ------
    ParameterError
        On frequencies that are not finite numbers in (0, inf) rad/s.
    """
    p = _params(params)
    return np.full(_omega(omega, positive=True).shape, p.b_d * p.rho)


def paper_effective_mass(omega, params=None):
    """The paper's reading of eq. 8: "effective mass" ``m_d w^alpha sin(alpha pi/2)`` (N/m, not kg).

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    p = _params(params)
    w = _omega(omega, positive=True)
    return p.m_d * w**p.alpha * math.sin(p.alpha * math.pi / 2.0)


def paper_effective_damping(omega, params=None):
    """The paper's reading of eq. 8: "effective damping" ``m_d w^alpha cos(alpha pi/2) + b_d (jw + rho)``.

    Complex-valued, as printed.

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    p = _params(params)
    w = _omega(omega, positive=True)
    return p.m_d * w**p.alpha * math.cos(p.alpha * math.pi / 2.0) + p.b_d * (1j * w + p.rho)


def _require_beta_range(p, what):
    check_range("alpha", p.alpha, 1, 2, why=f"for the {what} (beta = alpha - 1 in (0, 1))")
    return p.alpha - 1.0


def beta_mapped_admittance(params=None):
    """The paper's beta-mapped admittance (eq. 9) as a ``control.TransferFunction``.

    ``Y_9(s) = beta / (m_d s^2 + b_d (s + rho)) + (1 - beta) / (b_d (s + rho))``, ``beta = alpha - 1``.

    Paper: eq. 9

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.

    Raises
    ------
    ParameterError
        If ``alpha`` is not in (1, 2).
    """
    import control

    p = _params(params)
    beta = _require_beta_range(p, "beta-mapped model (eq. 9)")
    second = control.tf([beta], [p.m_d, p.b_d, p.b_d * p.rho])
    first = control.tf([1.0 - beta], [p.b_d, p.b_d * p.rho])
    sys = control.minreal(second + first, verbose=False)
    sys.name = "Y_eq9_beta_mapped"
    return sys


def eq10_admittance(params=None):
    """Admittance implied by the time-domain law of eq. 10, as a ``control.TransferFunction``.

    Eq. 10, ``e_f = (m_d/beta) e'' + b_d/(beta(1-beta)) (e' + rho)``, is one second-order filter:
    ``Y_10(s) = beta (1-beta) / ((1-beta) m_d s^2 + b_d (s + rho))``.  It is not eq. 9 (a parallel
    sum of two admittances); :mod:`foanalysis.paper.comparison` shows the difference.

    Paper: eq. 10

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    """
    import control

    p = _params(params)
    beta = _require_beta_range(p, "eq. 10 model")
    sys = control.tf([beta * (1.0 - beta)], [(1.0 - beta) * p.m_d, p.b_d, p.b_d * p.rho])
    sys.name = "Y_eq10"
    return sys


def io_admittance(params=None, order=2):
    """Integer-order admittance ``1 / (m_d s^order + b_d (s + rho) + k_d)`` (eq. 3, 5).

    ``order`` is 1 or 2: the ``alpha -> 1`` and ``alpha -> 2`` limits of eq. 6 (with ``k_d = 0``).

    Paper: eq. 3, eq. 5

    Parameters
    ----------
    params : ImpedanceParams, optional
        ``m_d, b_d, alpha, rho`` (and ``k_d``); the paper's defaults when omitted.
    order : {1, 2}
        The power of ``s`` of the mass term.
    """
    import control

    p = _params(params)
    if order not in (1, 2):
        raise ParameterError(f"order must be 1 or 2 for the integer-order admittance, got {order!r}")
    den = np.zeros(order + 1)
    den[0] += p.m_d
    den[-2] += p.b_d
    den[-1] += p.b_d * p.rho + p.k_d
    sys = control.tf([1.0], den)
    sys.name = f"Y_io{order}"
    return sys


@dataclass
class ApproximateAdmittance:
    """Admittance with ``s^alpha`` replaced by a rational filter, kept as zeros/poles/gain.

    Attributes
    ----------
    name : str
    zeros, poles : ndarray
    gain : float
    filter_zpk : tuple
        The ``(zeros, poles, gain)`` of the filter of ``s^alpha`` that was substituted.
    params : ImpedanceParams
        The impedance parameters the admittance was built from.
    """

    name: str
    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    filter_zpk: tuple
    params: ImpedanceParams

    def response(self, omega):
        """``1 / (m_d G(jw) + b_d (jw + rho))`` evaluated by direct substitution (full accuracy).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s.
        """
        w = np.asarray(omega, dtype=float)
        g = zpk_response(*self.filter_zpk, w)
        return 1.0 / (self.params.m_d * g + self.params.b_d * (1j * w + self.params.rho))

    @property
    def tf(self):
        """The admittance as a ``control.TransferFunction`` (built from zeros, poles, gain)."""
        import control

        return control.zpk(self.zeros, self.poles, self.gain, name=self.name)


def approximate_admittance(params=None, method="oustaloup", band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None, b=10.0, d=9.0, *,
                           wb=None, wh=None):
    """FO admittance with ``s^alpha`` replaced by an Oustaloup-type filter (eq. 6).

    Paper: eq. 6

    Parameters
    ----------
    params : ImpedanceParams, optional
        Paper defaults when omitted; ``alpha`` in (0, 2).
    method : {"oustaloup", "refined_oustaloup"}
    band : (float, float)
        Filter band ``(wb, wh)`` in rad/s.
    order : int
        Filter order ``N`` (``2N+1`` zero/pole pairs).
    N, wb, wh
        Deprecated spellings of ``order`` and ``band`` (DeprecationWarning; the old positional
        call ``approximate_admittance(params, method, wb, wh, N)`` still works).
    b, d : float
        Weights of the refined filter.

    Returns
    -------
    ApproximateAdmittance
        Zeros/poles/gain of ``Y ~ 1/(m_d G(s) + b_d (s + rho))``.  The poles are not found by
        rooting a high-degree polynomial: they are the eigenvalues of a balanced companion-arrowhead
        matrix built from the partial fractions of the filter, polished by Newton steps, so N = 20 on
        wide bands keeps full accuracy.  The admittance is :func:`fo_admittance_system` approximated
        by :func:`foanalysis.approx.realise.approximate`, the routine every FO system uses.
    """

    from ..approx.realise import approximate

    band, order = oustaloup_settings(band, order, "approximate_admittance", wb=wb, wh=wh, N=N,
                                     default_order=DEFAULT_ORDER)
    p = _params(params)
    check_range("alpha", p.alpha, 0, 2, why="for the Oustaloup-approximated admittance")
    if method == "oustaloup":
        filter_zpk = oustaloup_zpk(p.alpha, band, order)
    elif method == "refined_oustaloup":
        filter_zpk = refined_oustaloup_zpk(p.alpha, band, order, b=b, d=d)
    else:
        raise ParameterError(f"method must be one of 'oustaloup', 'refined_oustaloup', got {method!r}")
    ap = approximate(fo_admittance_system(p), method=method, band=band, order=order, b=b, d=d)
    return ApproximateAdmittance(f"Y_{method}", ap.zeros, ap.poles, ap.gain, filter_zpk, p)
