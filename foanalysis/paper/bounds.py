"""Closed-form bounds on the update rate ``sigma`` (eq. 17-20), numeric and vectorised.

Sign convention (stated once, used everywhere): in eq. 10 the force error is
``e_f = f_e - f_d`` (measured minus desired) and the environment is ``f_e = -k_e e`` under
ideal position tracking; ``c = f_d - f_e``.  The adaptive law (eq. 11) as printed,
``rho_k = rho_{k-1} + sigma beta (1-beta) c_{k-1} / b_d``, is then a negative feedback.
With ``S(s) = sum_{n>=1} e^{-nTs}`` the characteristic equation is
``(1-beta) m_d s^2 + b_d s + beta(1-beta) k_e (1 + sigma S(s)) = 0``.

The symbolic derivation that produces these formulas lives in :mod:`foanalysis.paper.derivation`
(Routh tables from :mod:`foanalysis.analysis.routh`); the tests check that both agree.

Variants (other choices the paper leaves open):

* ``sigma_bound_laurent``: the correct two-term Laurent expansion ``S ~ 1/(Ts) - 1/2``;
* ``sigma_bound_integral_law``: a continuous-time integral law, ``S -> 1/(Ts)``;
* ``sigma_bound_eq19_as_printed``: what eq. 19's first condition gives if taken literally;
* ``exact_s_root_shift``: with the exact ``S = 1/(e^{Ts} - 1)`` the characteristic quasi-polynomial
  has a root chain near ``s = 2 pi j k / T``; its real part is > 0 for every sigma > 0.

The formulas keep the paper's symbol ``T`` for the sample period; the functions take it as ``dt``
(the toolkit's one name for a sample period; the keyword ``T`` is deprecated).
"""
import numpy as np

from ..deprecation import renamed_kwargs
from ..errors import broadcast_shape, check_array, check_int

__all__ = [
    "check_loop_params",
    "sigma_bound_printed",
    "sigma_bound_derived",
    "sigma_bound_laurent",
    "sigma_bound_integral_law",
    "sigma_bound_eq19_as_printed",
    "exact_s_root_shift",
]


def check_loop_params(beta, dt, m_d, b_d, k_e=None):
    """Validate the loop parameters of eq. 10-11 as float arrays (not broadcast).

    ``beta`` in (0, 1), ``dt``, ``m_d``, ``b_d`` and ``k_e`` (when given) finite and > 0; scalars
    or arrays.  Shared by the bounds here and :func:`foanalysis.paper.sampled_data.validate_model_args`.

    Parameters
    ----------
    beta : float or array_like
        ``alpha - 1`` (eq. 9), in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s, the paper's T), desired mass and damping, > 0.
    k_e : float or array_like, optional
        Environment stiffness (N/m), > 0.

    Returns
    -------
    list of numpy.ndarray
        ``[beta, dt, m_d, b_d]``, then ``k_e`` if it was given.

    Raises
    ------
    ParameterError
        Naming the parameter, its first bad value and the allowed range, or the parameters
        whose shapes do not broadcast together.
    """
    named = [("dt", dt), ("m_d", m_d), ("b_d", b_d)] + ([("k_e", k_e)] if k_e is not None else [])
    out = [check_array("beta", beta, 0, 1, why="(beta = alpha - 1 of eq. 9)")]
    out += [check_array(name, v, lo=0) for name, v in named]
    broadcast_shape(**dict(zip(["beta"] + [n for n, _ in named], out)))
    return out


@renamed_kwargs(T="dt")
def sigma_bound_printed(beta, dt, m_d, b_d):
    """Upper bound on sigma as printed in eq. 20: ``b_d T beta (1-beta) / ((1-beta) m_d + b_d T)``.

    It is the correct Routh consequence of the printed eq. 17 (whose sigma term lacks the
    factor ``beta(1-beta)`` of eq. 11); 0.04219 at the Sec. 4.1 values.  Vectorised (broadcasting).

    Paper: eq. 20

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), > 0.

    Raises
    ------
    ParameterError
        Non-finite or non-positive values, or beta outside (0, 1).
    """
    beta, T, m_d, b_d = check_loop_params(beta, dt, m_d, b_d)
    return b_d * T * beta * (1 - beta) / ((1 - beta) * m_d + b_d * T)


@renamed_kwargs(T="dt")
def sigma_bound_derived(beta, dt, m_d, b_d):
    """Upper bound on sigma from the corrected derivation with the paper's ``S ~ (1 - Ts)/(Ts)``.

    Characteristic polynomial ``(1-beta) m_d T s^3 + b_d T s^2 + beta(1-beta) k_e T (1-sigma) s
    + beta(1-beta) sigma k_e``; Routh gives ``0 < sigma < b_d T / ((1-beta) m_d + b_d T)``
    (independent of k_e; 0.2009 at the Sec. 4.1 values).  Vectorised.

    Paper: eq. 17, eq. 20

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), > 0.
    """
    beta, T, m_d, b_d = check_loop_params(beta, dt, m_d, b_d)
    return b_d * T / ((1 - beta) * m_d + b_d * T) + 0.0 * beta


@renamed_kwargs(T="dt")
def sigma_bound_laurent(beta, dt, m_d, b_d):
    """Bound with ``S ~ 1/(Ts) - 1/2`` (Laurent series of ``1/(e^{Ts}-1)``): ``b_d T / ((1-beta) m_d + b_d T / 2)``.

    Characteristic polynomial ``(1-beta) m_d T s^3 + b_d T s^2 + beta(1-beta) k_e T (1 - sigma/2) s
    + beta(1-beta) sigma k_e``; 0.2234 at the Sec. 4.1 values.  Vectorised.

    Paper: eq. 17

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), > 0.
    """
    beta, T, m_d, b_d = check_loop_params(beta, dt, m_d, b_d)
    return b_d * T / ((1 - beta) * m_d + 0.5 * b_d * T) + 0.0 * beta


@renamed_kwargs(T="dt")
def sigma_bound_integral_law(beta, dt, m_d, b_d):
    """Bound for the continuous-time integral law ``rho' = sigma beta(1-beta) c / (b_d T)`` (``S -> 1/(Ts)``).

    Characteristic polynomial ``(1-beta) m_d T s^3 + b_d T s^2 + beta(1-beta) k_e T s + beta(1-beta) sigma k_e``;
    Routh gives ``sigma < b_d T / ((1-beta) m_d)`` (0.2514 at the Sec. 4.1 values).  Vectorised.

    Paper: eq. 17

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), > 0.
    """
    beta, T, m_d, b_d = check_loop_params(beta, dt, m_d, b_d)
    return b_d * T / ((1 - beta) * m_d) + 0.0 * beta


@renamed_kwargs(T="dt")
def sigma_bound_eq19_as_printed(beta, dt, m_d, b_d, k_e):
    """What eq. 19's first condition gives if read literally: ``b_d T beta(1-beta) / ((1-beta) m_d k_e + b_d T)``.

    The print drops k_e from the ``b_d T^2`` term, so this bound (6.6e-6 at the Sec. 4.1 values) depends on k_e
    and is dimensionally inconsistent; shown only to document the misprint.  Vectorised.

    Paper: eq. 19

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), environment stiffness (N/m), > 0.
    """
    beta, T, m_d, b_d, k_e = check_loop_params(beta, dt, m_d, b_d, k_e)
    return b_d * T * beta * (1 - beta) / ((1 - beta) * m_d * k_e + b_d * T)


@renamed_kwargs(T="dt")
def exact_s_root_shift(sigma, beta, dt, m_d, b_d, k_e, k=1):
    """First-order real part of the root near ``s = 2 pi j k / T`` with the exact ``S = 1/(e^{Ts}-1)``.

    The characteristic equation ``P(s) (e^{Ts} - 1) + sigma K = 0`` (``P = (1-beta) m_d s^2 + b_d s + K``,
    ``K = beta(1-beta) k_e``) has, at sigma = 0, roots ``s_k = 2 pi j k / T`` on the imaginary axis.  For small
    sigma they move by ``delta = -sigma K / (T P(s_k))``, whose real part
    ``sigma K ((1-beta) m_d w_k^2 - K) / (T |P(j w_k)|^2)`` is positive for every sigma > 0 as soon as
    ``w_k^2 > beta k_e / m_d``: the continuous-time delay-difference model (a neutral equation) is not
    asymptotically stable for any sigma > 0.  Vectorised over all arguments.

    Paper: eq. 16

    Parameters
    ----------
    sigma : float or array_like
        Update rate of eq. 11.
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), environment stiffness (N/m), > 0.
    k : int
        Which root ``s_k = 2 pi j k / T`` of the ``sigma = 0`` loop is followed, >= 1.
    """
    sigma = check_array("sigma", sigma, lo=0, lo_open=False)
    beta, T, m_d, b_d, k_e = check_loop_params(beta, dt, m_d, b_d, k_e)
    broadcast_shape(sigma=sigma, beta=beta, dt=T, m_d=m_d, b_d=b_d, k_e=k_e)
    k = check_int("k", k, lo=1)
    K = beta * (1 - beta) * k_e
    w = 2 * np.pi * k / T
    P = (1 - beta) * m_d * (1j * w) ** 2 + b_d * 1j * w + K
    return np.real(-sigma * K / (T * P))
