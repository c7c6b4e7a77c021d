"""FIR weights of ``s^a`` at a sample time: Grunwald-Letnikov and Lubich's BDF2, with a stated memory.

Grunwald-Letnikov replaces ``s`` by ``(1 - z^-1)/dt``, so ``s^a`` becomes the power series

    ``(1 - x)^a / dt^a = dt^-a sum_k w_k x^k``,   ``w_k = (-1)^k C(a, k)``,  ``x = z^-1``,

and Lubich's second-order convolution quadrature replaces it by the BDF2 generating function
``((1 - x) + (1 - x)^2 / 2) / dt = (3/2)(1 - x)(1 - x/3) / dt``, whose ``a``-th power is the
product of two binomial series, ``(3/2)^a (1 - x)^a (1 - x/3)^a``.  The short-memory principle
(Podlubny 1999, sec. 7.3) keeps the first ``memory`` weights (``memory * dt`` seconds): below about
``1/(memory dt)`` rad/s the truncated FIR no longer follows ``(j w)^a`` (the tail it drops carries
the low frequencies).
"""
import numpy as np

from ..errors import ParameterError, check_int

__all__ = ["FIR_RULES", "DEFAULT_MEMORY", "fir_weights", "binomial_series"]

FIR_RULES = ("gl", "lubich2")
DEFAULT_MEMORY = 200  # samples: 200 taps per power (their roots, for the sections, stay cheap)


def binomial_series(alpha, n):
    """``C(alpha, k)`` for ``k = 0..n`` by the recurrence ``C(a, k) = C(a, k-1) (a - k + 1)/k``.

    Parameters
    ----------
    alpha : float
        Any real order.
    n : int
        Last index, >= 0.
    """
    out = np.ones(n + 1)
    for k in range(1, n + 1):
        out[k] = out[k - 1] * (alpha - k + 1) / k
    return out


def fir_weights(alpha, memory=DEFAULT_MEMORY, rule="gl"):
    """The first ``memory`` coefficients (ascending in ``z^-1``) of the FIR of ``s^alpha`` times ``dt^alpha``.

    Parameters
    ----------
    alpha : float
        The order (any real; an integer one gives a finite series, exact once ``memory > alpha``).
    memory : int
        Number of taps kept, 1..100000 (the memory length is ``memory * dt`` s).
    rule : {"gl", "lubich2"}
        Grunwald-Letnikov ``(1 - x)^a`` or Lubich's BDF2 ``(3/2)^a (1 - x)^a (1 - x/3)^a``.

    Returns
    -------
    ndarray
        ``memory`` weights; divide by ``dt^alpha`` for the operator at sample time ``dt``.

    Examples
    --------
    >>> fir_weights(0.5, 4).round(4).tolist()
    [1.0, -0.5, -0.125, -0.0625]
    """
    memory = check_int("memory", memory, lo=1, hi=100_000)
    if rule not in FIR_RULES:
        raise ParameterError(f"rule must be one of {', '.join(FIR_RULES)}, got {rule!r}")
    k = np.arange(memory)
    gl = binomial_series(float(alpha), memory - 1) * (-1.0) ** k
    if rule == "gl":
        return gl
    third = gl * (1.0 / 3.0) ** k
    return 1.5 ** float(alpha) * np.convolve(gl, third)[:memory]
