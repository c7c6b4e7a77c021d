"""The z-plane maps behind :func:`.discretise.discretisation`: generating functions and zeros/poles/gain.

* :func:`generating_series`, :func:`generating_pade`: the power series and the ``[n/n]`` Pade
  approximant (the CFE convergent) of ``((1 - x)/(1 + a x))^alpha``, ``x = z^-1``;
* :func:`indirect_zpk`: the continuous Oustaloup realisation mapped root by root (bilinear with
  pre-warping, matched) or sampled as one state space behind a zero-order hold;
* :func:`direct_zpk`: each power of ``s`` replaced by a generating function (CFE, power series,
  the short-memory FIR of :mod:`.fir`), the result's roots in ``z``.

The methods themselves are described in :mod:`.discretise`.
"""
import math

import numpy as np

from ..errors import ParameterError, check_int
from .fir import DEFAULT_MEMORY, binomial_series, fir_weights

__all__ = ["generating_series", "generating_pade", "indirect_zpk", "zoh_zpk", "direct_zpk", "clean_roots", "gain_at",
           "FIR_METHODS"]

FIR_METHODS = {"gl-fir": "gl", "lubich-fir": "lubich2"}
# x-coefficient ``a`` of the rule's denominator (1 + a x) and the scale of ``w`` times dt
_RULES = {"tustin": (1.0, 2.0), "al-alaoui": (1.0 / 7.0, 8.0 / 7.0), "euler": (0.0, 1.0)}


def _rule(name):
    if name not in _RULES:
        raise ParameterError(f"rule must be one of {', '.join(_RULES)}, got {name!r}")
    return _RULES[name]


def generating_series(alpha, n, rule="tustin"):
    """Power-series coefficients of ``((1 - x)/(1 + a x))^alpha`` up to ``x^n`` (ascending).

    Parameters
    ----------
    alpha : float
        The order.
    n : int
        Last power kept, >= 0.
    rule : {"tustin", "al-alaoui", "euler"}
        ``a = 1``, ``1/7`` or ``0`` (the scale ``2/dt``, ``8/(7 dt)``, ``1/dt`` is not included).

    Returns
    -------
    ndarray
        ``n + 1`` coefficients; for ``"euler"`` the Grunwald-Letnikov weights ``(-1)^k C(alpha, k)``.
    """
    a, _ = _rule(rule)
    n = check_int("n", n, lo=0)
    k = np.arange(n + 1)
    first = binomial_series(alpha, n) * (-1.0) ** k        # (1 - x)^alpha
    second = binomial_series(-alpha, n) * a ** k           # (1 + a x)^-alpha
    return np.convolve(first, second)[: n + 1]


def generating_pade(alpha, n, rule="tustin"):
    """``[n/n]`` Pade approximant ``P(x)/Q(x)`` of ``((1 - x)/(1 + a x))^alpha`` (ascending, ``Q(0) = 1``).

    The convergents of Chen & Moore's continued-fraction expansion are these approximants; for
    Tustin ``Q(x) = P(-x)/P(0)`` (the function is ``1/f(-x)``), e.g. ``n = 3``:
    ``P = 15 - 15 alpha x + 6 alpha^2 x^2 + (4 alpha - alpha^3) x^3`` up to a factor.

    Parameters
    ----------
    alpha : float
        The order (fractional; an integer one is exact at ``n >= |alpha|``).
    n : int
        Degree of numerator and denominator, 1..20.
    rule : {"tustin", "al-alaoui", "euler"}
        The generating function.

    Returns
    -------
    p, q : ndarray
    """
    n = check_int("n", n, lo=1, hi=20)
    c = generating_series(alpha, 2 * n, rule)
    # sum_j q_j c_{k-j} = 0 for k = n+1..2n, q_0 = 1
    rows = np.array([[c[k - j] for j in range(1, n + 1)] for k in range(n + 1, 2 * n + 1)])
    q = np.concatenate(([1.0], np.linalg.solve(rows, -c[n + 1: 2 * n + 1])))
    p = np.array([np.dot(q[: k + 1], c[k::-1]) for k in range(n + 1)])
    return p, q


def clean_roots(roots):
    """Roots whose imaginary part is round-off (``<= 1e-12 |r|``) made real.

    Parameters
    ----------
    roots : array_like of complex
    """
    r = np.asarray(roots, dtype=complex)
    return np.where(np.abs(r.imag) <= 1e-12 * np.maximum(np.abs(r), 1e-300), r.real + 0j, r)


def gain_at(zeros, poles, z0, value):
    """The gain ``k`` with ``k prod(z0 - zeros)/prod(z0 - poles) = value`` (products in logs: no overflow).

    Parameters
    ----------
    zeros, poles : ndarray of complex
    z0 : complex
        The matching point.
    value : complex
        The response wanted there.
    """
    shape = np.exp(np.sum(np.log(z0 - zeros)) - np.sum(np.log(z0 - poles)))
    return value / shape


def indirect_zpk(g, dt, method, band, order, prewarp, rolloff):
    """Zeros, poles, gain in ``z`` and the continuous Oustaloup realisation of the indirect methods.

    Parameters
    ----------
    g : FOTF
    dt : float
        Sample time, s.
    method : {"oustaloup-bilinear", "oustaloup-matched", "zoh"}
    band : (float, float)
        Oustaloup band, rad/s.
    order : int
        Oustaloup ``N``.
    prewarp : float or None
        Pre-warping frequency of the bilinear map.
    rolloff : float or None
        Roll-off corner of an improper realisation.
    """
    from .realise import approximate

    wb, wh = band
    ap = approximate(g, method="oustaloup", band=band, order=order, rolloff=rolloff)
    zc, pc = np.asarray(ap.zeros, complex), np.asarray(ap.poles, complex)
    excess = pc.size - zc.size
    wm = math.sqrt(wb * wh)
    if method == "oustaloup-bilinear":
        c = 2.0 / dt if prewarp is None else prewarp / math.tan(prewarp * dt / 2.0)
        zd = np.concatenate(((c + zc) / (c - zc), -np.ones(excess)))
        pd = (c + pc) / (c - pc)
        # gain of prod (s - r) under s = c (z-1)/(z+1): k prod(c - z_i) / prod(c - p_i), in logs
        k = ap.gain * np.exp(np.sum(np.log(c - zc)) - np.sum(np.log(c - pc)))
        k = float(k.real)
    elif method == "zoh":
        zd, pd, k = zoh_zpk(ap, dt, wm)
    else:
        zd = np.concatenate((np.exp(zc * dt), -np.ones(excess)))
        pd = np.exp(pc * dt)
        z0 = np.exp(1j * wm * dt)
        k = float(abs(gain_at(zd, pd, z0, ap.response([wm])[0]))) * np.sign(ap.gain)
    return clean_roots(zd), clean_roots(pd), k, ap


def zoh_zpk(ap, dt, wm):
    """Zeros, poles, gain of the ZOH equivalent of the balanced sections ``ap.ss`` (:mod:`.discretise`).

    Parameters
    ----------
    ap : Approximation
        The continuous realisation.
    dt : float
        Sample time, s.
    wm : float
        Frequency (rad/s) where the gain is matched.
    """
    import control

    sampled = control.sample_system(ap.ss, dt, "zoh")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (sampled.A, sampled.B, sampled.C, sampled.D))
    pd = np.exp(np.asarray(ap.poles, complex) * dt)
    zd = np.asarray(sampled.zeros(), dtype=complex)
    zd = zd[np.isfinite(zd)]
    z0 = np.exp(1j * wm * dt)
    # the sampled state space at z0 by one linear solve (no polynomial): the gain's reference
    val = (C @ np.linalg.solve(z0 * np.eye(A.shape[0]) - A, B) + D)[0, 0]
    return zd, pd, float(gain_at(zd, pd, z0, val).real)


def direct_zpk(g, dt, method, band, order, memory=DEFAULT_MEMORY):
    """Zeros, poles, gain in ``z`` of the direct and FIR methods, and the numerator and denominator in ``z^-1``.

    Parameters
    ----------
    g : FOTF
    dt : float
        Sample time, s.
    method : str
        A direct (``*-cfe``, ``*-pse``) or FIR (:data:`FIR_METHODS`) method.
    band : (float, float)
        Band, rad/s (the gain is matched at its geometric centre).
    order : int
        CFE degree or last series power.
    memory : int
        Taps per power of the FIR methods.
    """
    P = np.polynomial.polynomial
    rule = {"tustin-cfe": "tustin", "al-alaoui-cfe": "al-alaoui", "tustin-pse": "tustin", "euler-pse": "euler"
            }.get(method, "euler")
    a, scale = _rule(rule)
    scale = scale / dt
    num_terms = [(a_, c) for a_, _, c in g.num_nodelay.terms]
    den_terms = [(a_, c) for a_, _, c in g.den.terms]
    if method in FIR_METHODS and len(den_terms) == 1:
        # over a monomial c s^lam (an FOPID as parsed): each term's own power, one FIR, no ratio of series
        lam, cd = den_terms[0]
        num_terms, den_terms = [(a_ - lam, c / cd) for a_, c in num_terms], [(0, 1.0)]
    orders = sorted({t[0] for t in num_terms} | {t[0] for t in den_terms})
    parts = {}
    for alpha in orders:
        n, f = math.floor(alpha), alpha - math.floor(alpha)
        if method in FIR_METHODS:  # the whole power, integer part included (its series is exact)
            parts[alpha] = (fir_weights(float(alpha), memory, FIR_METHODS[method]) / dt ** float(alpha), np.ones(1))
            continue
        if f == 0:
            p, q = np.ones(1), np.ones(1)
        elif method.endswith("cfe"):
            p, q = generating_pade(float(f), order, rule)
        else:
            p, q = generating_series(float(f), order, rule), np.ones(1)
        one, den1 = np.array([1.0, -1.0]), np.array([1.0, a])
        for _ in range(abs(n)):
            p, q = (P.polymul(p, one), P.polymul(q, den1)) if n > 0 else (P.polymul(p, den1), P.polymul(q, one))
        parts[alpha] = (scale ** float(alpha) * p, q)
    common = {}
    for alpha, (p, q) in parts.items():
        common[alpha] = q
    def combine(terms):
        out = np.zeros(1)
        for alpha, c in terms:
            term = float(c) * parts[alpha][0]
            for beta, q in common.items():
                if beta != alpha:
                    term = P.polymul(term, q)
            out = P.polyadd(out, term)
        return out
    num, den = combine(num_terms), combine(den_terms)
    def roots_in_z(c):
        c = np.trim_zeros(np.where(np.abs(c) > 1e-14 * np.max(np.abs(c)), c, 0.0), "b")
        lead0 = np.flatnonzero(c)[0]        # x^lead0 factor: lead0 poles at z = 0
        c = c[lead0:]
        return 1.0 / clean_roots(P.polyroots(c)) if c.size > 1 else np.zeros(0, complex), lead0, c.size - 1
    zx, zl, zdeg = roots_in_z(num)
    px, pl, pdeg = roots_in_z(den)
    # N(x)/D(x) with x = 1/z: z^(pdeg + pl - zdeg - zl) prod(z - z_i)/prod(z - p_i), up to the gain
    shift = (pdeg + pl) - (zdeg + zl)
    zd = np.concatenate((zx, np.zeros(max(shift, 0))))
    pd = np.concatenate((px, np.zeros(max(-shift, 0))))
    wm = math.sqrt(band[0] * band[1])
    z0 = np.exp(1j * wm * dt)
    val = P.polyval(1.0 / z0, num) / P.polyval(1.0 / z0, den)
    k = gain_at(zd, pd, z0, val)
    return clean_roots(zd), clean_roots(pd), float(k.real), (num, den)
