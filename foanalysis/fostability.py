"""Exact stability test of FO pseudo-polynomials ``P(s) = sum_k a_k s^{alpha_k}``.

Stability here means: ``1/P(s)`` is BIBO stable, i.e. ``P`` has no zero with
``|arg s| <= pi/2`` on the principal Riemann sheet ``|arg s| < pi`` (Matignon 1996; Bonnet &
Partington 2000).  Two independent methods:

1. **Matignon's commensurate-order theorem.**  With the exact base order
   ``q = gcd(alpha_k)`` (orders are exact fractions, see :mod:`foanalysis.fopoly`) and
   ``w = s^q``, ``P`` becomes an ordinary polynomial ``Q(w) = sum a_k w^{alpha_k/q}``;
   ``P`` is stable iff every root of ``Q`` has ``|arg w| > q pi/2``.  For ``q > 1`` the test
   uses ``q/m`` with ``m = ceil(q)`` (still a base order, and ``<= 1`` so that ``w -> s`` is a
   bijection of the sector ``|arg w| < q pi`` onto the principal sheet).  Roots of ``Q`` come
   from the companion-matrix eigenvalues (``numpy.roots``), the few physically relevant ones
   polished by Newton steps on the sparse ``Q`` (a handful of terms, any degree).
2. **Argument principle** on the exact FO function along the imaginary axis (principal
   branch; works for any real orders, commensurate or not).  With conjugate symmetry the
   number of zeros in the closed right half-plane is
   ``Z = alpha_max/2 - (phi(inf) - phi(0))/pi``, ``phi(w) = arg P(j w)`` continuous.  ``phi(0)``
   is ``arg a_0`` (a factor ``s^{alpha_min}`` is split off first: a zero at the branch point
   ``s = 0`` is reported as marginal), ``phi(inf)`` is the asymptote
   ``arg a_max + alpha_max pi/2``; both ends are taken where one term dominates the others by
   4:1, so the phase there is within ``asin(1/4)`` of its limit.  The grid between is refined
   (vectorised) until every phase step is below ``pi/4``.  The cost does not depend on the
   degree in ``w``, so fine base orders (0.001) cost nothing extra.

Both methods count the unstable zeros; :func:`fo_stability` reports both and whether they agree.
"""
import math
from dataclasses import dataclass, field
from fractions import Fraction

from .errors import ParameterError, check_int
from .fopoly import FOPoly, parse_fo_poly

__all__ = ["FOStabilityResult", "fo_stability", "matignon_test", "argument_principle_test"]

# Relative angle tolerance for "on the boundary |arg w| = q pi/2" (marginal stability).
_ANGLE_TOL = 1e-9
# Above this degree in w the dense companion eigenproblem (O(n^3)) is not attempted.
MAX_DEGREE = 3000
# Roots listed in full up to this degree; above, only those on the principal sheet.
_LIST_ALL = 64


@dataclass
class FOStabilityResult:
    """Verdict of :func:`fo_stability`; ``as_dict()`` gives plain JSON-ready data."""

    poly: FOPoly
    stable: bool
    method: str
    commensurate_order: Fraction = None
    matignon: dict = None
    argument_principle: dict = field(default_factory=dict)

    @property
    def agree(self):
        """True/False if both methods ran and agree/disagree; None if only one ran."""
        if self.matignon is None or not self.matignon.get("applicable"):
            return None
        return bool(self.matignon["stable"] == self.argument_principle["stable"])

    def as_dict(self):
        q = self.commensurate_order
        return {
            "polynomial": str(self.poly),
            "stable": bool(self.stable),
            "commensurate_order": None if q is None else float(q),
            "commensurate_order_exact": None if q is None else str(q),
            "method": self.method,
            "matignon": self.matignon,
            "argument_principle": self.argument_principle,
            "methods_agree": self.agree,
        }


def _sparse_q(coefs, degs, w):
    """``Q(w)`` and ``Q'(w)`` from the few nonzero terms (no dense coefficient vector)."""
    import numpy as np

    w = np.asarray(w, dtype=complex)[..., None]
    c = np.asarray(coefs, dtype=float)
    n = np.asarray(degs, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        pw = np.where(n == 0, 1.0, w ** n)
        dpw = np.where(n == 0, 0.0, n * w ** np.maximum(n - 1, 0))
    return (c * pw).sum(-1), (c * dpw).sum(-1)


def _polish(coefs, degs, roots, steps=4):
    """A few Newton steps on the sparse Q; a step is kept only if it lowers |Q|."""
    import numpy as np

    r = np.array(roots, dtype=complex)
    for _ in range(steps):
        f, df = _sparse_q(coefs, degs, r)
        ok = np.abs(df) > 0
        cand = np.where(ok, r - np.where(ok, f / np.where(ok, df, 1), 0), r)
        fc, _ = _sparse_q(coefs, degs, cand)
        r = np.where(np.abs(fc) < np.abs(f), cand, r)
    return r


def matignon_test(poly, max_degree=MAX_DEGREE):
    """Matignon's commensurate-order test (method 1).

    Parameters
    ----------
    poly : str or FOPoly
    max_degree : int
        Largest degree in ``w`` attempted (dense eigenvalues are O(n^3)).

    Returns
    -------
    dict
        ``applicable``, ``stable``, ``base_order`` (exact gcd), ``test_order`` (the ``q`` of the
        theorem, ``<= 1``), ``degree_w``, ``threshold_rad`` (``q pi/2``), ``roots_w``
        (``[re, im]``, by increasing ``|arg|``), ``abs_arg_rad``, ``roots_s`` (the zeros of ``P``
        on the principal sheet), ``n_unstable``, ``marginal``, ``min_margin_rad``.
    """
    import numpy as np

    p = parse_fo_poly(poly)
    max_degree = check_int("max_degree", max_degree, lo=1)
    q = p.commensurate_order()
    if q == 0:
        return {"applicable": True, "stable": True, "base_order": "0", "degree_w": 0,
                "n_unstable": 0, "marginal": False, "roots_w": [], "abs_arg_rad": [],
                "roots_s": [], "note": "constant: no zeros"}
    m = math.ceil(q) if q > 1 else 1
    qt = q / m
    degs = [int(o / qt) for o in p.orders]
    n = degs[0]
    out = {"applicable": n <= max_degree, "base_order": str(q), "base_order_float": float(q),
           "test_order": str(qt), "test_order_float": float(qt), "degree_w": n,
           "threshold_rad": float(qt) * math.pi / 2}
    if n > max_degree:
        out["note"] = f"degree {n} in w exceeds max_degree={max_degree}; not attempted"
        return out
    dense = np.zeros(n + 1)
    for d, c in zip(degs, p.coefficients):
        dense[n - d] = c
    roots = np.roots(dense).astype(complex)  # trailing zero coefficients come back as exact zero roots
    ang = np.abs(np.angle(roots))
    sheet = (ang < float(qt) * math.pi) & (roots != 0)
    roots[sheet] = _polish(p.coefficients, degs, roots[sheet])
    ang = np.abs(np.angle(roots))
    thr = float(qt) * math.pi / 2
    zero = roots == 0
    tol = _ANGLE_TOL * max(thr, 1e-300) + 1e-12
    unstable = zero | (ang <= thr + tol)
    marginal = zero | (np.abs(ang - thr) <= tol)
    order = np.argsort(np.where(zero, -1.0, ang), kind="stable")
    listed = order if n <= _LIST_ALL else order[(sheet | zero)[order]]
    s_roots = np.abs(roots[sheet]) ** (1 / float(qt)) * np.exp(1j * np.angle(roots[sheet]) / float(qt))
    out.update(
        stable=bool(not unstable.any()),
        n_unstable=int(unstable.sum()),
        marginal=bool(marginal.any()),
        min_margin_rad=float(np.min(np.where(zero, -thr, ang - thr))),
        roots_w=[[float(z.real), float(z.imag)] for z in roots[listed]],
        abs_arg_rad=[float(a) for a in np.where(zero, 0.0, ang)[listed]],
        roots_listed="all" if n <= _LIST_ALL else "principal sheet (|arg w| < q pi) only",
        roots_s=[[float(z.real), float(z.imag)] for z in s_roots[np.argsort(-s_roots.real)]],
    )
    return out


def _axis_values(orders, coefs, logw):
    """``P(j w) / S(w)`` with ``S = max_k |a_k| w^{alpha_k} > 0`` at ``w = exp(logw)``.

    Scaling by a positive ``S`` leaves the phase unchanged and keeps the evaluation finite
    at ``w = 1e-1000`` or ``1e+1000`` (fine base orders put the ends of the axis there).
    Also returns ``|P| / sum_k |a_k| w^{alpha_k}`` (1 = no cancellation, 0 = a zero).
    """
    import numpy as np

    o = np.asarray(orders, dtype=float)
    c = np.asarray(coefs, dtype=float)
    logmag = o * logw[:, None] + np.log(np.abs(c))
    rel = np.exp(logmag - logmag.max(axis=1, keepdims=True))
    terms = np.sign(c) * rel * np.exp(1j * o * math.pi / 2)
    val = terms.sum(axis=1)
    return val, np.abs(val) / rel.sum(axis=1)


def _axis_phase(orders, coefs, log_lo, log_hi, tol=math.pi / 4, max_rounds=60):
    """Continuous ``arg P(j w)`` on a log grid over ``[lo, hi]``, refined where it turns fast.

    Returns the grid (ln w), the phase steps, the smallest relative ``|P|`` and whether the
    refinement stalled on a jump of ~pi (a zero on the imaginary axis).
    """
    import numpy as np

    decades = max((log_hi - log_lo) / math.log(10), 1.0)
    lw = np.linspace(log_lo, log_hi, int(200 * decades) + 1)
    stalled = False
    for _ in range(max_rounds):
        val, rel = _axis_values(orders, coefs, lw)
        step = np.angle(val[1:] / val[:-1])
        bad = np.abs(step) > tol
        if not bad.any():
            break
        width = (lw[1:] - lw[:-1])[bad]
        if width.max() < 1e-13:  # a jump that does not shrink: zero on the axis
            stalled = True
            break
        lw = np.sort(np.concatenate((lw, 0.5 * (lw[:-1][bad] + lw[1:][bad]))))
    else:  # pragma: no cover
        stalled = True
    return lw, step, float(rel.min()), stalled


def argument_principle_test(poly):
    """Argument-principle test on the principal branch (method 2; any real orders).

    Returns
    -------
    dict
        ``stable``, ``n_unstable`` (zeros in ``|arg s| <= pi/2`` with multiplicity, a zero at
        ``s = 0`` included; None if a zero sits on the imaginary axis, where the count is
        ambiguous), ``zero_at_origin``, ``on_axis``, ``winding_count`` (the unrounded ``Z``),
        ``omega_range``, ``n_points``.
    """
    p = parse_fo_poly(poly)
    amin = p.orders[-1]
    # Split off s^amin: it has no zero on the sheet except at the branch point s = 0.
    red = FOPoly(tuple((o - amin, c) for o, c in p.terms))
    if len(red.terms) == 1:
        return {"stable": amin == 0, "n_unstable": 0 if amin == 0 else 1,
                "zero_at_origin": amin > 0, "on_axis": False, "winding_count": 0.0,
                "omega_range": None, "n_points": 0}
    orders = [float(o) for o in red.orders]
    coefs = list(red.coefficients)
    k = len(orders) - 1
    la_top, la0 = math.log(abs(coefs[0])), math.log(abs(coefs[-1]))
    # Below lo the constant dominates 4:1, above hi the top term does (module docstring);
    # in logs, because fine orders put lo and hi far outside the float range.
    log_lo = min((math.log(0.25 / k) + la0 - math.log(abs(c))) / o
                 for o, c in zip(orders[:-1], coefs[:-1]))
    log_hi = max((math.log(k / 0.25) + math.log(abs(c)) - la_top) / (orders[0] - o)
                 for o, c in zip(orders[1:], coefs[1:]))
    log_lo, log_hi = min(log_lo, log_hi) - 1.0, max(log_lo, log_hi) + 1.0
    lw, step, rel_min, stalled = _axis_phase(orders, coefs, log_lo, log_hi)
    phi0 = math.atan2(0.0, coefs[-1])
    val0, _ = _axis_values(orders, coefs, lw[:1])
    start = math.remainder(float(math.atan2(val0[0].imag, val0[0].real)) - phi0, 2 * math.pi)
    phi_hi = phi0 + start + float(step.sum())
    asym = math.atan2(0.0, coefs[0]) + orders[0] * math.pi / 2
    phi_inf = phi_hi + math.remainder(asym - phi_hi, 2 * math.pi)
    z = orders[0] / 2 - (phi_inf - phi0) / math.pi
    on_axis = bool(stalled or rel_min <= 1e-12)
    n_rhp = int(round(z))
    if not on_axis and abs(z - n_rhp) > 1e-6:  # pragma: no cover - a missed phase step
        raise ParameterError(f"argument principle did not close (winding {z:.6f}); polynomial {p}")
    n_unstable = None if on_axis else n_rhp + (1 if amin > 0 else 0)
    return {"stable": bool(not on_axis and n_unstable == 0), "n_unstable": n_unstable,
            "zero_at_origin": bool(amin > 0), "on_axis": on_axis, "winding_count": float(z),
            "omega_range": [float(log_lo / math.log(10)), float(log_hi / math.log(10))],
            "omega_range_is": "log10(rad/s)", "n_points": int(lw.size)}


def fo_stability(poly, max_degree=MAX_DEGREE):
    """Decide whether an FO pseudo-polynomial is stable (all zeros in ``|arg s| > pi/2``).

    Parameters
    ----------
    poly : str or FOPoly or sequence of (order, coefficient)
        E.g. ``"0.8s^2.2 + 0.5s^0.9 + 1"`` or the characteristic polynomial
        ``m_d s^alpha + b_d s + k_e`` of eq. 6 with ``rho = 0``.
    max_degree : int
        Largest degree in ``w = s^q`` for Matignon's test; above it only the argument
        principle decides (``method = "argument-principle"``).

    Returns
    -------
    FOStabilityResult
        ``stable``, ``method`` ("matignon" when it applies, else "argument-principle"),
        ``commensurate_order`` (exact), both methods' details.

    Raises
    ------
    ParseError
        On an unparsable polynomial (with the position).

    Examples
    --------
    >>> r = fo_stability("0.8s^2.2 + 0.5s^0.9 + 1")
    >>> r.commensurate_order
    Fraction(1, 10)
    >>> r.stable == r.argument_principle["stable"]
    True
    """
    p = parse_fo_poly(poly)
    mat = matignon_test(p, max_degree=max_degree)
    arg = argument_principle_test(p)
    q = p.commensurate_order()
    if mat.get("applicable"):
        stable, method = mat["stable"], "matignon"
    else:
        stable, method = arg["stable"], "argument-principle"
    return FOStabilityResult(poly=p, stable=bool(stable), method=method,
                             commensurate_order=None if q == 0 else q,
                             matignon=mat, argument_principle=arg)
