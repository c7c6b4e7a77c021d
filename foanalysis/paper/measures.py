"""Measurements on the analytic models that the claims of :mod:`.claims` need (no drawing).

* :func:`contact_phase_margin`: phase margin of the contact loop ``k_e Y(jw)`` against the order
  (the "lower order is more stable" claim of Sec. 3.1 / Fig. 2);
* :func:`ordering_ranges`: where curves drawn against frequency are ordered by alpha (captions of
  the effective mass and damping figure are generated from it);
* :func:`phase_approach`: how close the exact admittance phase comes to ``-90 alpha`` deg at the top
  of a plotted range, and where it would get there (the Fig. 2 caption);
* :func:`w_plane_explanation`: why the backward-Euler, Tustin and forward-Euler bounds of the sampled
  loop differ from the Routh bounds of the same substitutions (eq. 17-20);
* :func:`laurent_S`: the Laurent series of ``S = sum_{n>=1} e^{-nTs} = 1/(e^{Ts} - 1)`` (eq. 17).
"""
import math

import numpy as np

from ..deprecation import renamed_kwargs
from .params import PAPER_DEFAULT as _P, PAPER_SCENARIO as _S

__all__ = ["contact_phase_margin", "ordering_ranges", "phase_approach", "w_plane_explanation", "laurent_S",
           "exact_bound_by_law", "eq8_identity_error"]


def contact_phase_margin(alphas, m_d=_P.m_d, b_d=_P.b_d, k_e=_S.k_e, omega=None):
    """Phase margin of the position-based contact loop ``L(jw) = k_e Y(jw)`` for each order.

    Under ideal tracking the environment ``f_e = -k_e e`` closes the loop around the admittance
    ``Y = 1/(m_d s^alpha + b_d s)`` (eq. 6 with ``rho = 0``, eq. 5 at ``alpha = 2``), so the
    characteristic equation is ``m_d s^alpha + b_d s + k_e = 0``.  The margin is
    ``180 + arg L(j w_c)`` at the crossover ``|L(j w_c)| = 1``.

    Paper: Fig. 2

    Parameters
    ----------
    alphas : sequence of float
        Orders in (1, 2] (2 is the integer-order impedance of eq. 5).
    m_d, b_d, k_e : float
    omega : ndarray, optional
        Search grid (default 1e-1..1e5 rad/s, 20001 log points).

    Returns
    -------
    dict
        ``alpha -> {"crossover_rad_s": w_c, "phase_margin_deg": pm}``.
    """
    w = np.logspace(-1, 5, 20001) if omega is None else np.asarray(omega, dtype=float)
    out = {}
    for a in alphas:
        z = m_d * w**a * np.exp(1j * a * math.pi / 2) + 1j * b_d * w
        L = k_e / z
        mag = np.abs(L)
        i = int(np.flatnonzero((mag[:-1] >= 1.0) & (mag[1:] < 1.0))[0])
        # log-linear interpolation of the crossover between grid points i, i+1
        f = math.log(mag[i]) / (math.log(mag[i]) - math.log(mag[i + 1]))
        wc = math.exp(math.log(w[i]) + f * (math.log(w[i + 1]) - math.log(w[i])))
        zc = m_d * wc**a * np.exp(1j * a * math.pi / 2) + 1j * b_d * wc
        out[float(a)] = {"crossover_rad_s": float(wc), "phase_margin_deg": float(180.0 + np.degrees(np.angle(k_e / zc)))}
    return out


def ordering_ranges(omega, alphas, curves):
    """Where curves ``curves[i](omega)`` are ordered by ``alphas[i]``.

    Parameters
    ----------
    omega : ndarray
        Frequencies in rad/s, increasing.
    alphas : sequence of float
        The orders, one curve each.
    curves : ndarray, shape (len(alphas), len(omega))
        The values compared across orders.

    Returns
    -------
    dict
        ``"increasing_in_alpha"``: bool (N,) per frequency, every curve above the one of the next
        lower alpha; ``"decreasing_in_alpha"`` the reverse; ``"increasing_from_rad_s"`` the lowest grid
        frequency from which the curves are increasing in alpha up to the end of the grid (None if
        never), ``"decreasing_up_to_rad_s"`` the highest frequency up to which they are decreasing
        in alpha from the start of the grid (None if not at the start).
    """
    w = np.asarray(omega, dtype=float)
    order = np.argsort(np.asarray(alphas, dtype=float))
    c = np.asarray(curves, dtype=float)[order]
    d = np.diff(c, axis=0)
    inc = np.all(d > 0, axis=0)
    dec = np.all(d < 0, axis=0)
    inc_from = None
    if inc[-1]:
        bad = np.flatnonzero(~inc)
        inc_from = float(w[bad[-1] + 1]) if bad.size else float(w[0])
    dec_to = None
    if dec[0]:
        bad = np.flatnonzero(~dec)
        dec_to = float(w[bad[0] - 1]) if bad.size else float(w[-1])
    return {"increasing_in_alpha": inc, "decreasing_in_alpha": dec, "increasing_from_rad_s": inc_from,
            "decreasing_up_to_rad_s": dec_to}


def phase_approach(alpha, omega_top, m_d=_P.m_d, b_d=_P.b_d, within_deg=5.0):
    """How near the exact admittance phase is to its high-frequency limit ``-90 alpha`` deg.

    ``Y = 1/(m_d (jw)^alpha + b_d jw)`` tends to ``-90 alpha`` deg only where
    ``m_d w^alpha >> b_d w``, i.e. far above ``(b_d/m_d)^(1/(alpha-1))``.

    Parameters
    ----------
    alpha : float
        FO order.
    omega_top : float
        Top of the plotted range, rad/s.
    m_d, b_d : float
        Desired mass and damping.
    within_deg : float
        How near ``-90 alpha`` deg counts as there.

    Returns
    -------
    dict
        ``"phase_at_top_deg"`` (at ``omega_top``), ``"limit_deg"`` (``-90 alpha``),
        ``"within_at_top"`` (bool, within ``within_deg``), ``"reached_at_rad_s"`` (the frequency from
        which the phase stays within ``within_deg`` of the limit; bisection on the exact phase).
    """
    def phase(w):
        return float(np.degrees(np.angle(1.0 / (m_d * w**alpha * np.exp(1j * alpha * math.pi / 2) + 1j * b_d * w))))

    limit = -90.0 * alpha
    top = phase(omega_top)
    # the phase falls monotonically from -90 towards -90 alpha: bisect on log w
    lo, hi = math.log(1e-3), math.log(1e30)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if abs(phase(math.exp(mid)) - limit) <= within_deg:
            hi = mid
        else:
            lo = mid
    return {"phase_at_top_deg": top, "limit_deg": limit, "within_at_top": abs(top - limit) <= within_deg,
            "reached_at_rad_s": math.exp(hi), "within_deg": within_deg}


@renamed_kwargs(T="dt")
def w_plane_explanation(sigma, beta=_P.beta, dt=_S.dt, m_d=_P.m_d, b_d=_P.b_d, k_e=_S.k_e):
    """Roots of the corrected eq. 17 at ``sigma``, judged by Routh and by the backward-Euler map.

    The corrected eq. 17 ``(1-beta) m_d T w^3 + b_d T w^2 + beta(1-beta) k_e T (1-sigma) w +
    beta(1-beta) k_e sigma`` is, in ``w = (z-1)/(Tz)``, the characteristic polynomial of the loop
    whose filter is discretised by backward Euler (:mod:`foanalysis.paper.sampled_data`).  Routh asks for
    ``Re w < 0``; the discrete loop is stable iff ``|z| = 1/|1 - wT| < 1``, i.e. ``|1 - wT| > 1``, a
    region that contains the left half-plane and more.  Between the two bounds a root has
    ``Re w > 0`` and ``|1 - wT| > 1``: unstable by Routh, stable as a sampled loop.  ``dt`` is the
    sample period ``T`` (``T``: deprecated keyword); the defaults are the Sec. 4.1 parameter sets.

    Parameters
    ----------
    sigma : float
        Update rate.
    beta : float
        ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float
        Sample period (s), desired mass, damping, environment stiffness (N/m).

    Returns
    -------
    dict
        ``roots`` (complex list), ``max_real`` (1/s), ``min_abs_1_minus_wT``, ``routh_stable``,
        ``backward_euler_stable``.
    """
    g = beta * (1.0 - beta) * k_e
    coeffs = [(1.0 - beta) * m_d * dt, b_d * dt, g * dt * (1.0 - sigma), g * sigma]
    r = np.roots(coeffs)
    return {"sigma": float(sigma), "roots": [complex(x) for x in r], "max_real": float(np.max(r.real)),
            "min_abs_1_minus_wT": float(np.min(np.abs(1.0 - r * dt))),
            "routh_stable": bool(np.all(r.real < 0)), "backward_euler_stable": bool(np.all(np.abs(1.0 - r * dt) > 1.0))}


def laurent_S(order=2):
    """Laurent coefficients of ``1/(e^x - 1)`` at ``x = Ts = 0`` (sympy): ``[1, -1/2, 1/12, ...]`` for
    ``x^-1, x^0, x^1, ...`` as exact strings, and the paper's ``(1 - x)/x`` coefficients ``[1, -1]``.

    Paper: eq. 17

    Parameters
    ----------
    order : int
        The series is kept up to ``x^(order - 1)`` (coefficients of ``x^-1 .. x^(order-1)``).
    """
    import sympy as sp

    x = sp.Symbol("x")
    ser = sp.series(1 / (sp.exp(x) - 1), x, 0, order).removeO()
    coeffs = [str(sp.nsimplify(ser.coeff(x, k))) for k in range(-1, order)]
    paper = sp.expand((1 - x) / x)
    return {"exact": coeffs, "paper": [str(paper.coeff(x, -1)), str(paper.coeff(x, 0))]}


@renamed_kwargs(T="dt")
def exact_bound_by_law(beta=_P.beta, dt=_S.dt, m_d=_P.m_d, b_d=_P.b_d, k_e=_S.k_e):
    """Exact sampled-data bound on sigma of the eq. 10 loop under each adaptive law the paper prints.

    * ``"eq11"``: ``rho_k = rho_{k-1} + sigma beta(1-beta) c_{k-1}/b_d`` (eq. 11, with the factor);
    * ``"eq7_gain"``: ``rho_k = rho_{k-1} + sigma c_{k-1}/b_d`` (the gain of eq. 7, sampled; the law of
      the printed eq. 17), i.e. eq. 11 with ``sigma / (beta(1-beta))``: its bound is the eq. 11 bound
      times ``beta(1-beta)``.

    Paper: eq. 11, eq. 20

    Parameters
    ----------
    beta : float
        ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float
        Sample period (s), desired mass, damping, environment stiffness (N/m).

    Returns
    -------
    dict
        ``{"eq11": float, "eq7_gain": float}``.
    """
    from .sampled_data import critical_sigma

    crit = float(np.asarray(critical_sigma(beta, dt, m_d, b_d, k_e)))
    return {"eq11": crit, "eq7_gain": crit * beta * (1.0 - beta)}


def eq8_identity_error(omega, m_d=_P.m_d, b_d=_P.b_d, alpha=_P.alpha, rho=_P.rho):
    """Largest relative difference between eq. 8 as printed and ``m_d (jw)^alpha + b_d (jw + rho)`` (eq. 6).

    Eq. 8: ``Z = m_d w^alpha cos(alpha pi/2) + b_d (jw + rho) + j m_d w^alpha sin(alpha pi/2)``; the reference
    uses the principal branch ``(jw)^alpha = exp(alpha log(jw))`` computed by numpy's complex power.

    Paper: eq. 8

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, > 0.
    m_d, b_d : float
        Desired mass and damping.
    alpha : float
        FO order.
    rho : float
        Damping compensation.
    """
    w = np.asarray(omega, dtype=float)
    ref = m_d * (1j * w) ** alpha + b_d * (1j * w + rho)
    printed = (m_d * w**alpha * math.cos(alpha * math.pi / 2) + b_d * (1j * w + rho)
               + 1j * m_d * w**alpha * math.sin(alpha * math.pi / 2))
    return float(np.max(np.abs(printed - ref) / np.abs(ref)))
