"""More rational approximations of ``s^r`` in zero/pole/gain form: CFE, Matsuda, Carlson.

Each works on the fractional part ``f = r - floor(r)`` in (0, 1) (the integer part is exact, zeros or
poles at the origin, as in :mod:`.oustaloup`), in the normalised variable ``x = s / w0`` with
``w0 = sqrt(wb wh)`` the band's geometric centre, so that ``s^f = w0^f x^f`` and the polynomials stay
of order one:

* ``cfe_zpk``: the ``[N/N]`` Pade approximant of ``(1 + y)^f`` at ``y = x - 1`` (the truncated
  continued-fraction expansion of Vinagre et al. 2000; exact at ``s = w0``, accurate around it);
* ``matsuda_zpk``: Thiele's continued fraction interpolating ``x^f`` at ``2N + 1`` log-spaced
  points of the band, on the real axis (Matsuda & Fujii 1993): ``H(w_i) = w_i^f`` exactly;
* ``carlson_zpk``: Carlson & Halijak's Newton iteration for ``x^(1/m)``,
  ``H <- H ((m-1) H^m + (m+1) x) / ((m+1) H^m + (m-1) x)`` from ``H = 1``, ``order`` iterations
  (``f`` must be ``1/m``; for ``r = -1/m`` the iteration runs on ``G = 1/x`` and gives, e.g. for
  ``s^-0.5`` and two iterations, ``(s^4 + 36 s^3 + 126 s^2 + 84 s + 9)/(9 s^4 + 84 s^3 + 126 s^2 +
  36 s + 1)`` at ``w0 = 1``).

All are biproper, so :func:`.realise.approximate` uses them for whole systems exactly as it uses
the Oustaloup filters (``method="cfe" | "matsuda" | "carlson"``).
"""
import math

import numpy as np

from ..errors import ParameterError, check_int
from .defaults import DEFAULT_BAND, DEFAULT_ORDER

__all__ = ["cfe_zpk", "matsuda_zpk", "carlson_zpk", "charef_zpk", "pade_coefficients"]

P = np.polynomial.polynomial


def pade_coefficients(c, n):
    """``[n/n]`` Pade approximant ``p/q`` (ascending, ``q[0] = 1``) of the series ``c`` (>= ``2n + 1`` terms).

    Parameters
    ----------
    c : array_like
        Taylor coefficients, ascending.
    n : int
        Degree of numerator and denominator.
    """
    c = np.asarray(c, dtype=float)
    rows = np.array([[c[k - j] for j in range(1, n + 1)] for k in range(n + 1, 2 * n + 1)])
    q = np.concatenate(([1.0], np.linalg.solve(rows, -c[n + 1: 2 * n + 1])))
    p = np.array([np.dot(q[: k + 1], c[k::-1]) for k in range(n + 1)])
    return p, q


def _setup(r, band, order, hi):
    from .oustaloup import check_band, split_order

    wb, wh = check_band(*band)
    order = check_int("order", order, lo=1, hi=hi)
    n, f = split_order(r)
    return math.sqrt(wb * wh), (wb, wh), order, n, f


def _finish(n, zeros, poles, gain):
    zeros, poles = np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex)
    if n > 0:
        zeros = np.concatenate((zeros, np.zeros(n)))
    elif n < 0:
        poles = np.concatenate((poles, np.zeros(-n)))
    zeros = np.where(np.abs(zeros.imag) <= 1e-12 * np.abs(zeros), zeros.real, zeros)
    poles = np.where(np.abs(poles.imag) <= 1e-12 * np.abs(poles), poles.real, poles)
    if np.all(zeros.imag == 0) and np.all(poles.imag == 0):
        zeros, poles = zeros.real, poles.real
    return np.sort(zeros), np.sort(poles), float(gain)


def _ratio_to_zpk(num, den, w0, f):
    """``w0^f num(x)/den(x)`` (ascending coefficients in ``x = s/w0``) as zeros, poles, gain in ``s``."""
    num, den = np.trim_zeros(num, "b"), np.trim_zeros(den, "b")
    if num.size != den.size:
        raise ParameterError("the approximation is not biproper (a degenerate expansion): change the order")
    return w0 * P.polyroots(num), w0 * P.polyroots(den), w0**f * num[-1] / den[-1]


def cfe_zpk(r, band=DEFAULT_BAND, order=DEFAULT_ORDER):
    """Continued-fraction (Pade) approximation of ``s^r`` around the band's centre (module docstring).

    Parameters
    ----------
    r : float
        Any real order; its integer part is exact.
    band : (float, float)
        ``(wb, wh)`` in rad/s; the expansion point is ``sqrt(wb wh)``.
    order : int
        ``N`` in 1..12: ``N`` zeros and poles.

    Returns
    -------
    zeros, poles : ndarray
    gain : float
    """
    w0, _, order, n, f = _setup(r, band, order, 12)
    if f == 0.0:
        return _finish(n, [], [], 1.0)
    k = np.arange(2 * order + 1)
    c = np.ones(k.size)
    for j in range(1, k.size):
        c[j] = c[j - 1] * (f - j + 1) / j      # binomial series of (1 + y)^f
    p, q = pade_coefficients(c, order)
    # y = x - 1: roots in y shift by one; the leading coefficients are those in x
    zy, py = P.polyroots(p), P.polyroots(q)
    return _finish(n, w0 * (1.0 + zy), w0 * (1.0 + py), w0**f * p[-1] / q[-1])


def matsuda_zpk(r, band=DEFAULT_BAND, order=DEFAULT_ORDER):
    """Matsuda-Fujii interpolation of ``s^r`` at ``2 order + 1`` log-spaced points of the band.

    Parameters
    ----------
    r : float
        Any real order; its integer part is exact.
    band : (float, float)
        ``(wb, wh)`` in rad/s; the interpolation points span it.
    order : int
        ``N`` in 1..12: ``N`` zeros and poles.

    Returns
    -------
    zeros, poles : ndarray
    gain : float
    """
    w0, (wb, wh), order, n, f = _setup(r, band, order, 12)
    if f == 0.0:
        return _finish(n, [], [], 1.0)
    x = np.logspace(math.log10(wb / w0), math.log10(wh / w0), 2 * order + 1)
    v = x**f
    a = np.empty(x.size)
    for k in range(x.size):          # inverted differences, Thiele's continued fraction
        a[k] = v[k]
        v[k + 1:] = (x[k + 1:] - x[k]) / (v[k + 1:] - a[k])
    num, den = np.array([a[-1]]), np.ones(1)
    for k in range(x.size - 2, -1, -1):   # R <- a_k + (x - x_k)/R
        num, den = P.polyadd(a[k] * num, P.polymul([-x[k], 1.0], den)), num
    return _finish(n, *_ratio_to_zpk(num, den, w0, f))


def carlson_zpk(r, band=DEFAULT_BAND, order=2):
    """Carlson's Newton-iteration approximation of ``s^r`` for ``r - floor(r) = 1/m`` (or ``r = -1/m``).

    Parameters
    ----------
    r : float
        An order whose fractional part is ``1/m`` (``m`` = 2..5), or ``-1/m``.
    band : (float, float)
        ``(wb, wh)`` in rad/s; the iteration is exact at ``sqrt(wb wh)``.
    order : int
        Number of iterations, 1..3 (degrees 1, 4, 13 for ``m = 2``).

    Returns
    -------
    zeros, poles : ndarray
    gain : float

    Raises
    ------
    ParameterError
        When the fractional part is not ``1/m``, or the degree would pass 40.
    """
    w0, _, order, n, f = _setup(r, band, order, 3)
    if f == 0.0:
        return _finish(n, [], [], 1.0)
    inverse = r < 0 and abs(1.0 / -r - round(1.0 / -r)) < 1e-9   # s^(-1/m): iterate on G = 1/x
    m = round(1.0 / -r) if inverse else round(1.0 / f)
    if not 2 <= m <= 5 or abs(1.0 / m - (-r if inverse else f)) > 1e-9:
        raise ParameterError(f"carlson approximates s^(1/m) and s^(-1/m), m = 2..5 (fractional part 1/m): got r = {r:g}")
    gn, gd = (np.array([1.0]), np.array([0.0, 1.0])) if inverse else (np.array([0.0, 1.0]), np.array([1.0]))
    num, den = np.ones(1), np.ones(1)
    for _ in range(order):
        nm, dm = P.polypow(num, m), P.polypow(den, m)
        # H (m-1) H^m + (m+1) G  /  (m+1) H^m + (m-1) G, with H = N/D, G = gn/gd
        top = P.polyadd((m - 1) * P.polymul(nm, gd), (m + 1) * P.polymul(gn, dm))
        bot = P.polyadd((m + 1) * P.polymul(nm, gd), (m - 1) * P.polymul(gn, dm))
        num, den = P.polymul(num, top), P.polymul(den, bot)
        if num.size > 41:
            raise ParameterError(f"carlson at order {order} for m = {m} has degree above 40: take fewer iterations")
    if inverse:
        return _finish(0, *_ratio_to_zpk(num, den, w0, r))
    return _finish(n, *_ratio_to_zpk(num, den, w0, f))


def charef_zpk(alpha, pole, band=DEFAULT_BAND, ripple_db=1.0):
    """Charef's singularity-function approximation of the fractional pole ``1/(1 + s/pole)^alpha``.

    Poles ``p_i = p_0 (a b)^i`` and zeros ``z_i = a p_i`` (``i = 0..N-1``) with
    ``a = 10^(y/(10 (1 - alpha)))``, ``b = 10^(y/(10 alpha))``, ``p_0 = pole sqrt(b)``, ``y`` the
    ripple in dB and ``N`` the least number of poles reaching ``wh`` (Charef et al. 1992); unit DC
    gain.  The gain stays within ``y`` dB of the exact one up to ``wh / 10`` (tests); near ``wh``
    the last pole makes it roll off at -20 dB/decade instead of ``-20 alpha``.  Not a filter of
    ``s^f`` itself: :func:`.realise.approximate`'s ``"charef"`` builds one from it, the fractional
    zero ``(1 + s/pT)^f = (1 + s/pT) / (1 + s/pT)^(1-f)`` with ``pT`` two decades below the band.

    Parameters
    ----------
    alpha : float
        The fractional order, in (0, 1).
    pole : float
        The corner ``p_T`` in rad/s, > 0.
    band : (float, float)
        Only ``wh`` is used: the highest frequency the approximation must reach.
    ripple_db : float
        ``y`` in dB, > 0.

    Returns
    -------
    zeros, poles : ndarray
    gain : float
    """
    from ..errors import check_positive, check_range

    alpha = check_range("alpha", alpha, 0.0, 1.0)
    pole = check_positive("pole", pole)
    y = check_positive("ripple_db", ripple_db)
    from .oustaloup import check_band

    _, wh = check_band(*band)
    a = 10.0 ** (y / (10.0 * (1.0 - alpha)))
    b = 10.0 ** (y / (10.0 * alpha))
    p0 = pole * math.sqrt(b)
    count = max(1, math.ceil(math.log(wh / p0) / math.log(a * b)) + 1)
    if count > 200:
        raise ParameterError(f"charef needs {count} poles for this band and ripple (above 200): raise ripple_db")
    poles = -p0 * (a * b) ** np.arange(count)
    zeros = a * poles[:-1]
    # unit DC gain: prod(-z)/prod(-p) * gain = 1 (N - 1 zeros, N poles: strictly proper)
    gain = float(np.exp(np.sum(np.log(-poles)) - np.sum(np.log(-zeros))))
    return zeros, poles, gain
