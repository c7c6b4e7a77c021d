"""Convolution weights of the fractional operators: Grunwald-Letnikov (eq. 2), Lubich's BDF-p, and the
system sequence ``A_i = sum_k c_k h^-a_k w_i^{(a_k)}`` of a pseudo-polynomial that every scheme shares.
"""
import math

import numpy as np

from ..deprecation import renamed_kwargs
from ..errors import ParameterError, check_int, check_real
from .convolution import causal_convolve

__all__ = ["gl_weights", "lubich_weights", "system_sequence", "SCHEMES"]

SCHEMES = ("gl", "lubich1", "lubich2", "lubich3")


def gl_weights(alpha, n):
    """Grunwald-Letnikov weights ``C_i^alpha = (-1)^i binom(alpha, i)``, i = 0..n-1 (eq. 2).

    Paper: eq. 2

    Parameters
    ----------
    alpha : float
        Order (any real; negative orders give the GL integral).
    n : int
        Number of weights, >= 1.

    Returns
    -------
    ndarray, shape (n,)
        ``C_0 = 1``, ``C_i = C_{i-1} (1 - (alpha + 1) / i)``.
    """
    alpha = check_real("alpha", alpha)
    n = check_int("n", n, lo=1)
    from ..limits import check_cost

    check_cost(f"n = {n} GL weights", nbytes=24.0 * n, hint="ask for fewer weights")
    i = np.arange(1, n, dtype=float)
    return np.concatenate(([1.0], np.cumprod(1.0 - (alpha + 1.0) / i)))


def generating_factor_roots(p):
    """``(c, roots)`` with ``delta_p(z) = c (1 - z) prod_r (1 - z/r)``."""
    if p == 1:
        return 1.0, ()
    if p == 2:
        return 1.5, (3.0,)
    r = (7 + 1j * math.sqrt(39)) / 4
    return 11.0 / 6.0, (r, r.conjugate())



def lubich_weights(alpha, n, order=2):
    """First ``n`` coefficients of ``delta_p(z)^alpha`` (Lubich's BDF-p convolution weights).

    Parameters
    ----------
    alpha : float
        Order of the derivative (negative: integral).
    n : int
        Number of weights, >= 1.
    order : {1, 2, 3}
        p of the BDF generating polynomial; 1 gives the Grunwald-Letnikov weights.

    Examples
    --------
    >>> w = lubich_weights(1.0, 4, order=2)   # BDF2 for d/dt: 3/2, -2, 1/2, 0
    >>> [round(float(x), 12) for x in w]
    [1.5, -2.0, 0.5, 0.0]
    """
    order = check_int("order", order, lo=1, hi=3)
    n = check_int("n", n, lo=1)
    c, roots = generating_factor_roots(order)
    w = gl_weights(alpha, n) * c**alpha
    i = np.arange(n)
    if order == 2:
        w = causal_convolve(w, gl_weights(alpha, n) * (1.0 / roots[0]) ** i, n)
    elif order == 3:
        # conjugate pair: (1 - z/r)^a (1 - z/conj r)^a = |series|^2-type product, real
        q = gl_weights(alpha, n) * (1.0 / roots[0]) ** i
        pair = np.convolve(q, np.conj(q))[:n].real if n <= 4096 else _conv_complex(q, n)
        w = causal_convolve(w, pair, n)
    return w



def _conv_complex(q, n):
    from scipy.fft import fft, ifft, next_fast_len

    size = next_fast_len(2 * n - 1)
    return ifft(fft(q, size) * fft(np.conj(q), size))[:n].real


def _weights(order, n, scheme):
    if scheme == "gl":
        return gl_weights(order, n)
    if scheme in ("lubich1", "lubich2", "lubich3"):
        return lubich_weights(order, n, int(scheme[-1]))
    raise ParameterError(f"scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}")



@renamed_kwargs(h="dt")
def system_sequence(terms, n, dt, scheme="gl"):
    """``A_i = sum_k c_k dt^-a_k w_i^{(a_k)}``, i < n, batched over channels.

    Parameters
    ----------
    terms : sequence of (coefficients, order)
        ``coefficients`` a scalar or an array of shape (B,); ``order`` a scalar or an array (B,)
        (distinct orders are weighted once each).
    n : int
        Length of the sequence.
    dt : float
        Step, > 0 (``h``: deprecated keyword).
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}

    Returns
    -------
    ndarray, shape (B, n) (B = 1 for scalar coefficients and orders)
    """
    n = check_int("n", n, lo=1)
    rows = None
    for coef, order in terms:
        coef = np.atleast_1d(np.asarray(coef, dtype=float))
        order = np.atleast_1d(np.asarray(order, dtype=float))
        coef, order = np.broadcast_arrays(coef, order)
        uniq, inv = np.unique(order, return_inverse=True)
        table = np.stack([_weights(float(a), n, scheme) for a in uniq])  # one weight row per order
        part = (coef * dt ** (-order))[:, None] * table[inv]
        rows = part if rows is None else rows + part
    return rows
