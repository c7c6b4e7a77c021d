"""Closed-form bounds on the update rate ``sigma`` (eq. 17-20), numeric and vectorised.

Sign convention (stated once, used everywhere): in eq. 10 the force error is
``e_f = f_e - f_d`` (measured minus desired) and the environment is ``f_e = -k_e e`` under
ideal position tracking; ``c = f_d - f_e``.  The adaptive law (eq. 11) as printed,
``rho_k = rho_{k-1} + sigma beta (1-beta) c_{k-1} / b_d``, is then a negative feedback.
With ``S(s) = sum_{n>=1} e^{-nTs}`` the characteristic equation is
``(1-beta) m_d s^2 + b_d s + beta(1-beta) k_e (1 + sigma S(s)) = 0``.

The symbolic derivation that produces these formulas lives in ``derivations/`` and
:mod:`foanalysis.symbolic`; the tests check both agree.
"""
import numpy as np

__all__ = ["sigma_bound_printed", "sigma_bound_derived"]


def sigma_bound_printed(beta, T, m_d, b_d):
    """Upper bound on sigma as printed in eq. 20: ``b_d T beta (1-beta) / ((1-beta) m_d + b_d T)``.

    Vectorised over numpy arrays (broadcasting).
    """
    beta, T, m_d, b_d = (np.asarray(v, dtype=float) for v in (beta, T, m_d, b_d))
    return b_d * T * beta * (1 - beta) / ((1 - beta) * m_d + b_d * T)


def sigma_bound_derived(beta, T, m_d, b_d):
    """Upper bound on sigma from the corrected derivation with the paper's ``S ~ (1 - Ts)/(Ts)``.

    Characteristic polynomial ``(1-beta) m_d T s^3 + b_d T s^2 + beta(1-beta) k_e T (1-sigma) s
    + beta(1-beta) sigma k_e``; Routh gives ``0 < sigma < b_d T / ((1-beta) m_d + b_d T)``
    (independent of k_e).  Vectorised.
    """
    beta, T, m_d, b_d = (np.asarray(v, dtype=float) for v in (beta, T, m_d, b_d))
    return b_d * T / ((1 - beta) * m_d + b_d * T) + 0.0 * beta
