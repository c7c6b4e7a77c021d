"""The Mittag-Leffler function ``E_{alpha,beta}(z) = sum_k z^k / Gamma(alpha k + beta)``.

Evaluated by ``pymittagleffler`` (Garrappa's 2015 algorithm: Laplace-transform inversion on an
optimal contour, with the residues of the singularities), which this module validates and
vectorises.  It was checked before it was trusted (tests): ``E_1(z) = e^z``, ``E_2(-z^2) = cos z``,
``E_{1/2}(z) = e^{z^2} erfc(-z)``, and mpmath series at 120 digits for orders 0.3-1.9 on the real line
and in the complex plane, to 1e-13 relative where the value is not tiny.  It is what the closed form
of the step response of ``1/(s^alpha + 1)``, ``1 - E_alpha(-t^alpha)``, needs.
"""
from ..errors import ParameterError, check_range, check_real

__all__ = ["mittag_leffler"]


def mittag_leffler(z, alpha, beta=1.0):
    """``E_{alpha,beta}(z)``, vectorised over ``z``.

    Parameters
    ----------
    z : complex or array_like
        Arguments, anywhere in the complex plane (finite).
    alpha : float
        Order, ``0 < alpha <= 2`` (the orders of FO systems here; the algorithm is validated there).
    beta : float
        Second parameter, real (default 1).

    Returns
    -------
    complex ndarray (or complex for a scalar ``z``)

    Raises
    ------
    ParameterError
        On ``alpha`` outside (0, 2], a non-finite ``beta`` or ``z``.

    Examples
    --------
    >>> import math
    >>> abs(mittag_leffler(-1.0, 2.0) - math.cos(1.0)) < 1e-15
    True
    """
    import numpy as np
    import pymittagleffler

    alpha = check_range("alpha", alpha, 0, 2, hi_open=False, why="for mittag_leffler")
    beta = check_real("beta", beta)
    try:
        arr = np.asarray(z, dtype=complex)
    except (TypeError, ValueError):
        raise ParameterError(f"z must be complex numbers, got {z!r}") from None
    if not np.all(np.isfinite(arr)):
        raise ParameterError("z must be finite, got NaN or inf")
    out = np.asarray(pymittagleffler.mittag_leffler(arr.ravel(), alpha, beta), dtype=complex).reshape(arr.shape)
    return complex(out) if arr.ndim == 0 else out
