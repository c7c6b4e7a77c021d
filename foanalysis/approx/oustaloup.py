"""Oustaloup and refined Oustaloup filters of ``s^r`` in zero/pole/gain form, and their responses.

Conventions
-----------
* ``(j w)^alpha`` is taken on the principal branch: ``|w|^alpha exp(+-j alpha pi/2)`` with the
  sign of ``w`` (eq. 8).
* Oustaloup filters (arguments ``band = (wb, wh)`` and ``order = N``, the names of
  :meth:`foanalysis.systems.FOTF.approximate` and of FOMCON) use Oustaloup's ``2N+1`` zero/pole
  pairs, ``k = -N..N``:
  ``w'_k = wb mu^((k+N+(1-r)/2)/(2N+1))`` (zeros), ``w_k = wb mu^((k+N+(1+r)/2)/(2N+1))``
  (poles), ``mu = wh/wb``, gain ``wh^r``, for the fractional part ``r`` in (0, 1).  The
  integer part of the order is split off exactly (``floor``): ``s^2.3 = s^2 * s^0.3`` and
  ``s^-0.3 = s^-1 * s^0.7``, as exact zeros or poles at the origin.
* The refined (modified) Oustaloup filter of Xue, Zhao & Chen (2006) multiplies the same
  product by ``(d s^2 + b wh s) / (d (1-r) s^2 + b wh s + d r)`` with gain ``(d wh / b)^r``
  (``b = 10``, ``d = 9``), exactly as published and as FOMCON's ``new_fod`` builds it.  Inside the
  band that gain leaves a constant bias of ``20 r log10(d/b)`` dB (-0.27 dB at r = 0.3); the
  comparison tables show it and ``normalise=True`` removes it.
"""
import math

import numpy as np

from ..deprecation import oustaloup_settings
from ..errors import ParameterError, check_int, check_pair, check_positive, check_real
from .defaults import DEFAULT_BAND, DEFAULT_ORDER  # the toolbox's default band and order, one source

__all__ = [
    "DEFAULT_BAND",
    "DEFAULT_ORDER",
    "check_band",
    "split_order",
    "oustaloup_zpk",
    "refined_oustaloup_zpk",
    "oustaloup",
    "refined_oustaloup",
    "zpk_response",
]


def split_order(r):
    """Split ``r`` into ``(n, f)`` with integer ``n = floor(r)`` and ``f = r - n`` in [0, 1).

    Parameters
    ----------
    r : float
        Any real order.
    """
    r = check_real("r", r)
    n = math.floor(r)
    f = r - n
    if abs(f) < 1e-12 or abs(f - 1.0) < 1e-12:  # integer up to rounding
        n, f = round(r), 0.0
    return n, f


# Zero/pole form: 2N+1 first-order factors stay accurate for any N; the cap bounds the work.
MAX_N_ZPK = 1000
# TransferFunction form (polynomial coefficients): the poles recovered from them drift with N
# (relative error over 0.01-1000 rad/s: 2e-9 at N = 20, 4e-6 at N = 30, 2e-2 at N = 40).
MAX_N_TF = 20


def check_band(wb, wh):
    """A filter band ``0 < wb < wh`` (rad/s) as floats, or a ParameterError naming it.

    Parameters
    ----------
    wb, wh : float
        Band edges in rad/s.
    """
    return check_pair("band (wb, wh)", (check_positive("wb", wb), check_positive("wh", wh)), ordered=True,
                      message="{name} must have wb < wh, got wb={lo:g} >= wh={hi:g}")


def _check_band(band, order, max_n=MAX_N_ZPK):
    wb, wh = check_band(band[0], band[1])
    if max_n == MAX_N_TF and not isinstance(order, bool) and isinstance(order, (int, np.integer)) and order > MAX_N_TF:
        raise ParameterError(
            f"order must be an integer in [1, {MAX_N_TF}] for a TransferFunction, got {order}: beyond, the polynomial "
            f"coefficients of its {2 * MAX_N_TF + 1}+ sections lose the poles' accuracy (relative error 4e-6 at "
            f"order 30, 2e-2 at order 40); use oustaloup_zpk / refined_oustaloup_zpk (accurate up to order {MAX_N_ZPK})")
    order = check_int("order", order, lo=1, hi=max_n)
    return wb, wh, order


def _oustaloup_pairs(f, wb, wh, N):
    """Zeros, poles (negative reals) of Oustaloup's product for fractional order f in (0, 1)."""
    k = np.arange(-N, N + 1, dtype=float)
    mu = wh / wb
    zeros = -wb * mu ** ((k + N + 0.5 * (1.0 - f)) / (2 * N + 1))
    poles = -wb * mu ** ((k + N + 0.5 * (1.0 + f)) / (2 * N + 1))
    return zeros, poles


def _with_integer_part(n, zeros, poles):
    if n > 0:
        zeros = np.concatenate((zeros, np.zeros(n)))
    elif n < 0:
        poles = np.concatenate((poles, np.zeros(-n)))
    return zeros, poles


def oustaloup_zpk(r, band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None, *, wb=None, wh=None):
    """Zeros, poles and gain of Oustaloup's approximation of ``s^r`` on ``band = (wb, wh)``.

    Parameters
    ----------
    r : float
        Any real order; its integer part is exact (zeros/poles at 0).
    band : (float, float)
        Band edges ``(wb, wh)`` in rad/s, ``0 < wb < wh``.
    order : int
        Filter order ``N``: ``2N+1`` zero/pole pairs, >= 1.
    N, wb, wh
        Deprecated spellings of ``order`` and ``band`` (DeprecationWarning); the old positional
        call ``oustaloup_zpk(r, wb, wh, N)`` still works.

    Returns
    -------
    zeros, poles : ndarray
    gain : float

    Raises
    ------
    ParameterError
        On ``wb >= wh``, ``order < 1``, or non-finite values.

    Examples
    --------
    >>> z, p, k = oustaloup_zpk(0.5, band=(1e-2, 1e2), order=3)
    >>> z.size, p.size
    (7, 7)
    """
    band, order = oustaloup_settings(band, order, "oustaloup_zpk", wb=wb, wh=wh, N=N, default_order=DEFAULT_ORDER)
    wb, wh, N = _check_band(band, order)
    n, f = split_order(r)
    if f == 0.0:
        zeros, poles, gain = np.empty(0), np.empty(0), 1.0
    else:
        zeros, poles = _oustaloup_pairs(f, wb, wh, N)
        gain = wh**f
    zeros, poles = _with_integer_part(n, zeros, poles)
    return zeros, poles, float(gain)


def refined_oustaloup_zpk(r, band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None, b=10.0, d=9.0, normalise=False, *,
                          wb=None, wh=None):
    """Zeros, poles and gain of the refined Oustaloup approximation of ``s^r`` (Xue et al. 2006).

    ``s^f ~ (d wh / b)^f (d s^2 + b wh s) / (d (1-f) s^2 + b wh s + d f) prod (s + w'_k)/(s + w_k)``
    for the fractional part ``f``; the integer part is exact.

    Parameters
    ----------
    r, band, order
        As in :func:`oustaloup_zpk`.
    N : int, optional
        Deprecated spelling of ``order``.
    b, d : float
        Weights, > 0 (defaults 10 and 9).
    normalise : bool
        If True, scale the gain by ``(b/d)^f`` so the mid-band gain is exact.
    wb, wh : float, optional
        Deprecated spellings of ``band``.

    Returns
    -------
    zeros, poles : ndarray
    gain : float
    """
    band, order = oustaloup_settings(band, order, "refined_oustaloup_zpk", wb=wb, wh=wh, N=N,
                                     default_order=DEFAULT_ORDER)
    wb, wh, N = _check_band(band, order)
    b = check_positive("b", b)
    d = check_positive("d", d)
    n, f = split_order(r)
    if f == 0.0:
        zeros, poles, gain = np.empty(0), np.empty(0), 1.0
    else:
        zeros, poles = _oustaloup_pairs(f, wb, wh, N)
        # Second-order factor: numerator d s (s + b wh / d); denominator d(1-f) s^2 + b wh s + d f.
        den_roots = np.roots([d * (1.0 - f), b * wh, d * f])
        zeros = np.concatenate((zeros, [0.0, -b * wh / d]))
        poles = np.concatenate((poles, den_roots.real if np.all(np.isreal(den_roots)) else den_roots))
        gain = (d * wh / b) ** f * d / (d * (1.0 - f))
        if normalise:
            gain *= (b / d) ** f
    zeros, poles = _with_integer_part(n, zeros, poles)
    return zeros, poles, float(gain)


def zpk_response(zeros, poles, gain, omega):
    """Evaluate ``gain prod(jw - z) / prod(jw - p)`` on a frequency grid, vectorised.

    Products of first-order factors keep full accuracy where expanded polynomial
    coefficients of high order would not.

    Parameters
    ----------
    zeros, poles : array_like
        Complex zeros and poles.
    gain : float
        The gain.
    omega : array_like
        Frequencies in rad/s.
    """
    s = 1j * np.asarray(omega, dtype=float)
    out = np.full(s.shape, complex(gain))
    zeros, poles = np.asarray(zeros), np.asarray(poles)
    # Factors taken a few at a time, each product vectorised over the grid: multiplications
    # inside a chunk, one complex division per chunk (bounded range, no overflow).
    chunk = 8
    for i in range(0, max(zeros.size, poles.size), chunk):
        num = np.ones_like(out)
        den = np.ones_like(out)
        for z in zeros[i:i + chunk]:
            num *= s - z
        for p in poles[i:i + chunk]:
            den *= s - p
        out *= num / den
    return out


def _tf_name(kind, r):
    # python-control forbids '.' in system names.
    return f"{kind}_s^{r:g}".replace(".", "p")


def _to_tf(zeros, poles, gain, name):
    import control

    return control.zpk(zeros, poles, gain, name=name)


def oustaloup(r, band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None, *, wb=None, wh=None):
    """Oustaloup's filter for ``s^r`` as a ``control.TransferFunction`` (see :func:`oustaloup_zpk`).

    ``order`` is capped at :data:`MAX_N_TF` = 20 (ParameterError beyond): the TransferFunction keeps
    polynomial coefficients, whose poles lose accuracy for more sections; the zero/pole form
    :func:`oustaloup_zpk` stays accurate up to order 1000.  ``N``, ``wb``, ``wh``: deprecated
    spellings of ``order`` and ``band``.

    Parameters
    ----------
    r : float
        Any real order; its integer part is exact.
    band : (float, float)
        Band edges ``(wb, wh)`` in rad/s, ``0 < wb < wh``.
    order : int
        ``2 order + 1`` zero/pole pairs, 1 to :data:`MAX_N_TF`.
    N : int, optional
        Deprecated spelling of ``order``.
    wb, wh : float, optional
        Deprecated spellings of ``band``.

    Examples
    --------
    >>> G = oustaloup(0.5, band=(1e-2, 1e2), order=4)
    >>> bool(abs(abs(G(1j)) - 1.0) < 1e-2)
    True
    """
    band, order = oustaloup_settings(band, order, "oustaloup", wb=wb, wh=wh, N=N, default_order=DEFAULT_ORDER)
    _check_band(band, order, max_n=MAX_N_TF)
    return _to_tf(*oustaloup_zpk(r, band, order), name=_tf_name("oustaloup", r))


def refined_oustaloup(r, band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None, b=10.0, d=9.0, normalise=False, *, wb=None, wh=None):
    """Refined Oustaloup filter for ``s^r`` as a ``control.TransferFunction``.

    Parameters
    ----------
    r : float
        Any real order; its integer part is exact.
    band : (float, float)
        Band edges ``(wb, wh)`` in rad/s, ``0 < wb < wh``.
    order : int
        ``2 order + 1`` zero/pole pairs, 1 to :data:`MAX_N_TF`.
    N : int, optional
        Deprecated spelling of ``order``.
    b, d : float
        Weights, > 0 (Xue et al.: 10 and 9).
    normalise : bool
        Scale the gain by ``(b/d)^f`` so the mid-band gain is exact.
    wb, wh : float, optional
        Deprecated spellings of ``band``.
    """
    band, order = oustaloup_settings(band, order, "refined_oustaloup", wb=wb, wh=wh, N=N, default_order=DEFAULT_ORDER)
    _check_band(band, order, max_n=MAX_N_TF)
    return _to_tf(*refined_oustaloup_zpk(r, band, order, b=b, d=d, normalise=normalise),
                  name=_tf_name("refined_oustaloup", r))
