"""Exact stability test of FO pseudo-polynomials ``P(s) = sum_k a_k s^{alpha_k}``.

Stability here means: ``1/P(s)`` is BIBO stable, i.e. ``P`` has no zero with
``|arg s| <= pi/2`` on the principal Riemann sheet ``|arg s| < pi`` (Matignon 1996; Bonnet &
Partington 2000).  Two independent methods:

1. **Matignon's commensurate-order theorem.**  With the exact base order
   ``q = gcd(alpha_k)`` (orders are exact fractions, see :mod:`foanalysis.systems.fopoly`) and
   ``w = s^q``, ``P`` becomes an ordinary polynomial ``Q(w) = sum a_k w^{alpha_k/q}``;
   ``P`` is stable iff every root of ``Q`` has ``|arg w| > q pi/2``.  For ``q > 1`` the test
   uses ``q/m`` with ``m = ceil(q)`` (still a base order, and ``<= 1`` so that ``w -> s`` is a
   bijection of the sector ``|arg w| < q pi`` onto the principal sheet).  Roots of ``Q``:
   companion-matrix eigenvalues (``numpy.roots``, O(n^3)) up to degree 300; above, the
   Aberth-Ehrlich simultaneous iteration on the *sparse* ``Q`` (a handful of terms, so each
   Newton ratio costs O(K); O(n^2) per sweep), started on the Newton-polygon circles.  A base
   order of 0.001 with orders up to 2.2 (degree 2200) takes ~1 s instead of ~10-60 s for the
   dense eigenproblem.  The roots on the principal sheet are polished by Newton steps.
2. **Argument principle** on the exact FO function along the imaginary axis (principal
   branch; works for any real orders, commensurate or not).  With conjugate symmetry the
   number of zeros in the closed right half-plane is
   ``Z = alpha_max/2 - (phi(inf) - phi(0))/pi``, ``phi(w) = arg P(j w)`` continuous.  ``phi(0)``
   is ``arg a_0`` (a factor ``s^{alpha_min}`` is split off first: a zero at the branch point
   ``s = 0`` is counted once as unstable, ``zero_at_origin``), ``phi(inf)`` is the asymptote
   ``arg a_max + alpha_max pi/2``; both ends are taken where one term dominates the others by
   4:1, so the phase there is within ``asin(1/4)`` of its limit.  The grid between is refined
   (vectorised) until every phase step is below ``pi/4``.  The cost does not depend on the
   degree in ``w``, so fine base orders (0.001) cost nothing extra.

Both methods count the unstable zeros; :func:`fo_stability` reports both and whether they agree.
The result objects live in :mod:`foanalysis.systems.stability_results`.
"""
import math

from ..errors import ParameterError, check_int, require
from .fopoly import FOPoly, parse_fo_poly
from .stability_results import ArgumentPrincipleResult, FOStabilityResult, MatignonResult

__all__ = ["FOStabilityResult", "MatignonResult", "ArgumentPrincipleResult", "fo_stability", "matignon_test",
           "argument_principle_count",
           "argument_principle_test", "delayed_two_term_stability"]

# Relative angle tolerance for "on the boundary |arg w| = q pi/2" (marginal stability).
_ANGLE_TOL = 1e-9
# Above this degree in w Matignon's test is not attempted (Aberth costs O(n^2) per sweep).
MAX_DEGREE = 10000
# Up to this degree the roots come from the companion eigenvalues (O(n^3)), above from Aberth.
_DENSE_DEGREE = 300
# A Q with more terms than this is not sparse: the dense solver takes it up to _DENSE_MAX
# (companion eigenvalues: measured 4 s CPU at degree 1000, 50 s at 2000 for sum (k+1) s^(k/1000));
# above, Matignon's test is not attempted and the argument principle decides alone.
_SPARSE_TERMS = 32
_DENSE_MAX = 1000
# Aberth: at most this many (root, term) pairs per sweep (memory of the Newton ratios).
_ABERTH_WORK = 2_000_000
# Roots listed in full up to this degree; above, only those on the principal sheet.
_LIST_ALL = 64


def _newton_ratio(coefs, degs, z):
    """``Q(z) / Q'(z)`` of the sparse ``Q(w) = sum c_k w^{n_k}`` and ``|Q| / sum |c_k w^{n_k}|``.

    Each term is scaled by the largest ``|c_k z^{n_k}|`` (log domain), so ``z^3000`` neither
    overflows nor underflows; the ratio is scale-free.  O(K) per point for K terms.
    """
    import numpy as np

    z = np.asarray(z, dtype=complex)
    c = np.asarray(coefs, dtype=float)
    n = np.asarray(degs, dtype=float)
    logz = np.log(z)[:, None]
    expo = n * logz + np.log(np.abs(c))
    expo = expo - expo.real.max(axis=1, keepdims=True)
    terms = np.sign(c) * np.exp(expo)
    q = terms.sum(axis=1)
    dq = (terms * n).sum(axis=1) / z
    return q / dq, np.abs(q) / np.abs(terms).sum(axis=1)


def _initial_guesses(coefs, degs):
    """Starting points on the circles of the Newton polygon of ``log|c_k|`` against ``n_k``."""
    import numpy as np

    from .sheet_roots import upper_hull

    hull = upper_hull(zip(degs, np.log(np.abs(coefs))))
    z = []
    for (n0, l0), (n1, l1) in zip(hull[:-1], hull[1:]):
        m = n1 - n0
        r = math.exp((l0 - l1) / m)
        # an irrational offset keeps the guesses off the real axis and off each other
        z.append(r * np.exp(1j * (2 * math.pi * (np.arange(m) + 0.5) / m + 0.4)))
    return np.concatenate(z)


def _aberth_roots(coefs, degs, max_iter=200, tol=1e-13, block=512):
    """All roots of a sparse polynomial by the Aberth-Ehrlich iteration (as in MPSolve).

    ``degs`` descending with ``degs[-1] == 0``.  Each sweep costs O(N K) for the sparse
    Newton ratios plus O(N^2) for the pair sums (blocked, only over unconverged roots):
    against O(N^3) for the companion eigenvalues.  Returns ``(roots, converged)``.
    """
    import numpy as np

    z = _initial_guesses(coefs, degs)
    # z^n carries a relative phase error ~ n eps: ask no more than that of the corrections
    tol = max(tol, 20.0 * z.size * np.finfo(float).eps)
    active = np.ones(z.size, dtype=bool)
    with np.errstate(all="ignore"):
        for _ in range(max_iter):
            idx = np.flatnonzero(active)
            if idx.size == 0:
                break
            ratio, _ = _newton_ratio(coefs, degs, z[idx])
            pair = np.empty(idx.size, dtype=complex)
            for b in range(0, idx.size, block):
                ib = idx[b:b + block]
                d = z[ib, None] - z[None, :]
                d[np.arange(ib.size), ib] = np.inf  # drop the j = i term
                pair[b:b + block] = (1.0 / d).sum(axis=1)
            corr = ratio / (1.0 - ratio * pair)
            bad = ~np.isfinite(corr)
            # a collision (two equal iterates, Q' = 0): nudge off it and keep iterating
            corr[bad] = z[idx][bad] * 1e-7 * np.exp(1j * np.arange(bad.sum()))
            z[idx] -= corr
            active[idx] = bad | (np.abs(corr) > tol * np.abs(z[idx]))
        _, rel = _newton_ratio(coefs, degs, z)
    return z, bool(np.all(np.isfinite(z)) and np.all(rel < 1e-8))


def _polish(coefs, degs, roots, steps=3):
    """A few Newton steps on the sparse Q; a step is kept only if it lowers |Q| (relative)."""
    import numpy as np

    r = np.array(roots, dtype=complex)
    if r.size == 0:
        return r
    with np.errstate(all="ignore"):  # Q' = 0 at a multiple root: that candidate is NaN, not kept
        for _ in range(steps):
            ratio, rel = _newton_ratio(coefs, degs, r)
            cand = r - ratio
            _, rel_c = _newton_ratio(coefs, degs, cand)
            r = np.where(rel_c < rel, cand, r)
    return r


def matignon_test(poly, max_degree=MAX_DEGREE, solver="auto"):
    """Matignon's commensurate-order test (method 1).

    Parameters
    ----------
    poly : str or FOPoly
    max_degree : int
        Largest degree in ``w`` attempted.
    solver : {"auto", "dense", "aberth"}
        Roots of ``Q`` from the companion eigenvalues (O(n^3)) or the Aberth-Ehrlich
        iteration on the sparse ``Q`` (O(n^2) per sweep); "auto" takes dense up to degree 300.

    Returns
    -------
    MatignonResult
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
        return MatignonResult(applicable=True, stable=True, base_order="0", degree_w=0, n_unstable=0,
                              marginal=False, roots_w=[], abs_arg_rad=[], roots_s=[], note="constant: no zeros")
    m = math.ceil(q) if q > 1 else 1
    qt = q / m
    degs = [int(o / qt) for o in p.orders]
    n = degs[0]
    out = {"applicable": n <= max_degree, "base_order": str(q), "base_order_float": float(q),
           "test_order": str(qt), "test_order_float": float(qt), "degree_w": n,
           "threshold_rad": float(qt) * math.pi / 2}
    if n > max_degree:
        out["note"] = f"degree {n} in w exceeds max_degree={max_degree}; not attempted"
        return MatignonResult(**out)
    low = degs[-1]  # w^low factors out: exact zero roots (s = 0)
    sdeg = [d - low for d in degs]
    if solver not in ("auto", "dense", "aberth", "sheet"):
        raise ParameterError(f"solver must be one of auto, dense, aberth, sheet, got {solver!r}")
    k_terms = len(sdeg)
    if solver == "auto" and n - low > _DENSE_DEGREE and k_terms > _SPARSE_TERMS:
        # Aberth's Newton ratios cost O(n K): fast only for a sparse Q; a dense one is fine
        # for the companion eigenvalues up to _DENSE_MAX, and beyond both are too slow.
        if n - low <= _DENSE_MAX:
            solver = "dense"
        else:
            out.update(applicable=False,
                       note=f"degree {n} in w with {k_terms} terms: the companion eigenvalues would cost "
                       f"~{(n - low) ** 3:.2g} flops and {8 * (n - low) ** 2 / 2**20:.0f} MiB (limit degree "
                       f"{_DENSE_MAX}), Aberth ~{200 * (n - low) * (n - low + k_terms):.2g} operations (limit "
                       f"{_SPARSE_TERMS} terms); not attempted")
            return MatignonResult(**out)
    if solver == "aberth" and (n - low) * k_terms > _ABERTH_WORK:
        raise ParameterError(f"solver='aberth' on degree {n - low} with {k_terms} terms would need "
                             f"{(n - low) * k_terms:.3g} values per sweep (limit {_ABERTH_WORK:.3g}); use 'auto'")
    if solver == "dense" and n - low > 2 * _DENSE_MAX:
        raise ParameterError(f"solver='dense' on degree {n - low} would need a {n - low} x {n - low} companion "
                             f"matrix ({8 * (n - low) ** 2 / 2**20:.0f} MiB, ~{(n - low) ** 3:.2g} flops; limit degree "
                             f"{2 * _DENSE_MAX}); use 'auto'")
    sheet_x = None
    if solver == "sheet" or (solver == "auto" and n - low > _DENSE_DEGREE):
        # only the roots of Q on the principal sheet, at a cost free of n (sheet_roots); when
        # they cannot all be found, every root of Q as before
        from .sheet_roots import sheet_zeros

        sheet_x = sheet_zeros([float(o - p.orders[-1]) for o in p.orders], list(p.coefficients))
        if sheet_x is None and solver == "sheet":
            out.update(applicable=False, note="the zeros on the principal sheet could not all be found")
            return MatignonResult(**out)
    if sheet_x is None and (solver == "aberth" or (solver == "auto" and n - low > _DENSE_DEGREE)):
        from ..limits import check_cost

        # measured: ~6 s at degree 10000 (O(n^2) per sweep, tens of sweeps)
        check_cost(f"Matignon's test at degree {n - low} in w (max_degree = {max_degree})",
                   nbytes=16.0 * 512 * (n - low) * 4, seconds=6e-8 * (n - low) ** 2,
                   hint=f"keep max_degree at most {MAX_DEGREE}; the argument principle decides alone above it")
    if sheet_x is not None:
        # w = s^qt = exp(qt x): |arg w| = qt |Im x| < qt pi, on the sheet by construction
        nz = np.exp(float(qt) * sheet_x)
        solver = "Newton on the principal sheet (zeros counted by the argument principle along the cut)"
    elif solver == "dense" or (solver == "auto" and n - low <= _DENSE_DEGREE):
        dense = np.zeros(n - low + 1)
        for d, c in zip(sdeg, p.coefficients):
            dense[n - low - d] = c
        nz = np.roots(dense).astype(complex)
        solver = "companion eigenvalues (numpy.roots)"
    else:
        nz, converged = _aberth_roots(p.coefficients, sdeg)
        solver = "Aberth-Ehrlich on the sparse polynomial"
        if not converged:
            out.update(applicable=False, note="Aberth iteration did not converge")
            return MatignonResult(**out)
    roots = np.concatenate((nz, np.zeros(low, dtype=complex)))
    out["root_solver"] = solver
    ang = np.abs(np.angle(roots))
    # the principal sheet |arg s| < pi is |arg w| < q pi; an integer q has no cut (s^1 is single
    # valued), so there the negative real axis, arg w = pi, holds poles too
    sheet = ((ang < float(qt) * math.pi) | (qt.denominator == 1)) & (roots != 0)
    roots[sheet] = _polish(p.coefficients, sdeg, roots[sheet])
    ang = np.abs(np.angle(roots))
    thr = float(qt) * math.pi / 2
    zero = roots == 0
    tol = _ANGLE_TOL * max(thr, 1e-300) + 1e-12
    unstable = zero | (ang <= thr + tol)
    marginal = zero | (np.abs(ang - thr) <= tol)
    if sheet_x is not None:
        # the roots off the sheet were not computed: they have |arg w| >= qt pi = 2 thr, so a
        # margin of thr bounds theirs from below
        out["note"] = ("roots of Q off the principal sheet not computed (|arg w| >= q pi there); "
                       "min_margin_rad is over the sheet's roots and at most q pi/2")
    margins = np.concatenate((np.where(zero, -thr, ang - thr), [thr] if sheet_x is not None else []))
    order = np.argsort(np.where(zero, -1.0, ang), kind="stable")
    listed = order if n <= _LIST_ALL else order[(sheet | zero)[order]]
    # s = w^(1/q); |s| may exceed the float range for fine q (|w| = 3, q = 1/1000): inf then
    with np.errstate(over="ignore", invalid="ignore"):
        mag = np.exp(np.log(np.abs(roots[sheet])) / float(qt))
        arg_s = np.angle(roots[sheet]) / float(qt)
        s_roots = (np.where(np.cos(arg_s) == 0, 0.0, mag * np.cos(arg_s))
                   + 1j * np.where(np.sin(arg_s) == 0, 0.0, mag * np.sin(arg_s)))
    out.update(
        stable=bool(not unstable.any()),
        n_unstable=int(unstable.sum()),
        marginal=bool(marginal.any()),
        min_margin_rad=float(np.min(margins)),
        roots_w=[[float(z.real), float(z.imag)] for z in roots[listed]],
        abs_arg_rad=[float(a) for a in np.where(zero, 0.0, ang)[listed]],
        roots_listed="all" if n <= _LIST_ALL else "principal sheet (|arg w| < q pi) only",
        roots_s=[[float(z.real), float(z.imag)] for z in s_roots[np.argsort(-s_roots.real)]],
    )
    return MatignonResult(**out)


# Work limits of the argument principle: the grid starts at 200 points per decade of w but at
# most _AP_START points (and at most _AP_WORK / K for K terms), and refinement stops at
# _AP_MAX_POINTS points.  The phase of a sum of powers moves only where the dominant term
# changes, so a coarse start is refined where it turns; memory is bounded by evaluating in
# chunks of _AP_CHUNK values.
_AP_START = 100_000
_AP_WORK = 20_000_000
_AP_MAX_POINTS = 2_000_000
_AP_CHUNK = 1_000_000


def axis_values(orders, coefs, logw, delays=None, angle=math.pi / 2):
    """``P(j w) / S(w)`` (``P(w e^{i angle}) / S(w)`` for another ray) with ``S = max_k |a_k| w^{alpha_k} > 0`` at ``w = exp(logw)``.

    Scaling by a positive ``S`` leaves the phase unchanged and keeps the evaluation finite
    at ``w = 1e-1000`` or ``1e+1000`` (fine base orders put the ends of the axis there).
    Also returns ``|P| / sum_k |a_k| w^{alpha_k}`` (1 = no cancellation, 0 = a zero).
    Evaluated in chunks of rows so that memory stays below ~``_AP_CHUNK`` complex values.
    ``delays`` (s, one per term) turn term ``k`` by ``-L_k w``: a quasi-polynomial.
    """
    import numpy as np

    o = np.asarray(orders, dtype=float)
    c = np.asarray(coefs, dtype=float)
    L = None if delays is None or not any(delays) else np.asarray(delays, dtype=float)
    logw = np.asarray(logw, dtype=float)
    val = np.empty(logw.size, dtype=complex)
    rel_out = np.empty(logw.size)
    rows = max(1, _AP_CHUNK // o.size)
    rot = np.sign(c) * np.exp(1j * o * angle)
    logc = np.log(np.abs(c))
    for i in range(0, logw.size, rows):
        logmag = o * logw[i:i + rows, None] + logc
        rel = np.exp(logmag - logmag.max(axis=1, keepdims=True))
        turn = rot if L is None else rot * np.exp(-1j * L * np.exp(logw[i:i + rows, None]))
        v = (rel * turn).sum(axis=1)
        val[i:i + rows] = v
        rel_out[i:i + rows] = np.abs(v) / rel.sum(axis=1)
    return val, rel_out


def axis_phase(orders, coefs, log_lo, log_hi, tol=math.pi / 4, max_rounds=60, delays=None, start=None,
                angle=math.pi / 2):
    """Continuous ``arg P(j w)`` on a log grid over ``[lo, hi]``, refined where it turns fast.

    Returns the grid (ln w), the phase steps, the smallest relative ``|P|`` and whether the
    refinement stalled on a jump of ~pi (a zero on the imaginary axis).  Only the new
    midpoints are evaluated at each refinement round.  ``delays`` as in :func:`axis_values`;
    ``start`` overrides the number of starting points (a delay needs points per turn of ``L w``);
    ``angle`` the ray ``s = w e^{i angle}`` (the imaginary axis by default; the cut of the principal
    sheet, ``-pi``, for :mod:`foanalysis.systems.sheet_roots`).

    Raises
    ------
    ParameterError
        If the refinement would need more than ``_AP_MAX_POINTS`` points.
    """
    import numpy as np

    decades = max((log_hi - log_lo) / math.log(10), 1.0)
    if start is None:
        start = int(min(200 * decades, _AP_START, max(2000, _AP_WORK // max(1, len(orders))))) + 1
    lw = np.linspace(log_lo, log_hi, start)
    val, rel = axis_values(orders, coefs, lw, delays, angle)
    stalled = False
    for _ in range(max_rounds):
        with np.errstate(divide="ignore", invalid="ignore"):  # a zero on the axis: judged as on_axis
            step = np.angle(val[1:] / val[:-1])
        bad = np.abs(step) > tol
        if not bad.any():
            break
        width = (lw[1:] - lw[:-1])[bad]
        # a jump that does not shrink: zero on the axis (relative to the size of ln w there)
        if width.max() < 1e-13 * max(1.0, float(np.abs(lw).max())):
            stalled = True
            break
        mids = 0.5 * (lw[:-1][bad] + lw[1:][bad])
        if lw.size + mids.size > _AP_MAX_POINTS:
            raise ParameterError(
                f"the argument principle would need more than {_AP_MAX_POINTS} frequency points for this "
                f"polynomial (limit {_AP_MAX_POINTS}); its phase turns too often between 10^{log_lo / math.log(10):.3g} "
                f"and 10^{log_hi / math.log(10):.3g} rad/s")
        v_new, rel_new = axis_values(orders, coefs, mids, delays, angle)
        lw = np.concatenate((lw, mids))
        val = np.concatenate((val, v_new))
        rel = np.concatenate((rel, rel_new))
        order = np.argsort(lw, kind="stable")
        lw, val, rel = lw[order], val[order], rel[order]
    else:  # pragma: no cover
        stalled = True
    return lw, step, float(rel.min()), stalled


def argument_principle_test(poly):
    """Argument-principle test on the principal branch (method 2; any real orders).

    Parameters
    ----------
    poly : str or FOPoly or sequence of (order, coefficient)
        The pseudo-polynomial ``P``; any real orders.

    Returns
    -------
    ArgumentPrincipleResult
        ``stable``, ``n_unstable`` (zeros in ``|arg s| <= pi/2`` with multiplicity, a zero at
        ``s = 0`` included; None if a zero sits on the imaginary axis, where the count is
        ambiguous), ``zero_at_origin``, ``on_axis``, ``winding_count`` (the unrounded ``Z``),
        ``omega_range``, ``n_points``.

    Raises
    ------
    ParseError
        On an unparsable polynomial.
    ParameterError
        If the phase turns too often for the frequency-point limit.
    """
    p = parse_fo_poly(poly)
    amin = p.orders[-1]
    # Split off s^amin: it has no zero on the sheet except at the branch point s = 0.
    red = FOPoly(tuple((o - amin, c) for o, c in p.terms))
    if len(red.terms) == 1:
        return ArgumentPrincipleResult(stable=amin == 0, n_unstable=0 if amin == 0 else 1, zero_at_origin=amin > 0,
                                       on_axis=False, winding_count=0.0, omega_range=None, n_points=0)
    orders = [float(o) for o in red.orders]
    coefs = list(red.coefficients)
    log_lo, log_hi = dominance_range(orders, coefs)
    return argument_principle_count(orders, coefs, log_lo, log_hi, amin > 0, str(p))


def dominance_range(orders, coefs):
    """``(ln lo, ln hi)``: below ``|s| = lo`` the constant term dominates 4:1, above ``hi`` the top one.

    In logs, because fine orders put ``lo`` and ``hi`` far outside the float range (module
    docstring); widened by a factor ``e`` each side.

    Parameters
    ----------
    orders : sequence of float
        Decreasing, the last 0 (the factor ``s^amin`` split off).
    coefs : sequence of float
        Their non-zero coefficients.
    """
    k = len(orders) - 1
    la_top, la0 = math.log(abs(coefs[0])), math.log(abs(coefs[-1]))
    log_lo = min((math.log(0.25 / k) + la0 - math.log(abs(c))) / o
                 for o, c in zip(orders[:-1], coefs[:-1]))
    log_hi = max((math.log(k / 0.25) + math.log(abs(c)) - la_top) / (orders[0] - o)
                 for o, c in zip(orders[1:], coefs[1:]))
    return min(log_lo, log_hi) - 1.0, max(log_lo, log_hi) + 1.0


def argument_principle_count(orders, coefs, log_lo, log_hi, zero_at_origin, label, delays=None, start=None):
    """Zeros in ``Re s >= 0`` of ``P(s) = sum_k c_k s^{a_k} exp(-L_k s)`` from the phase of ``P(j w)``.

    The closing step shared by :func:`argument_principle_test` and, with delays, by
    :func:`foanalysis.systems.roots.delay_argument_principle`: ``Z = a_top/2 - (phi(inf) - phi(0))/pi``
    with ``phi(0)`` the phase of the constant term and ``phi(inf)`` that of the top term (which a
    retarded quasi-polynomial keeps delay-free), the phase continued on a refined grid in between.

    Parameters
    ----------
    orders : sequence of float
        Orders with the common factor ``s^amin`` split off, decreasing, the last 0.
    coefs : sequence of float
        Their coefficients (non-zero).
    log_lo, log_hi : float
        ``ln w`` of the ends of the scanned axis: below ``lo`` the constant term dominates, above
        ``hi`` the top term.
    zero_at_origin : bool
        Whether the factor split off, ``s^amin`` with ``amin > 0``, puts a zero at ``s = 0``
        (counted once as unstable).
    label : str
        The polynomial, for the message of a count that did not close.
    delays : sequence of float, optional
        Delay (s) of each term; None for a pseudo-polynomial.
    start : int, optional
        Starting grid points (default: 200 per decade, bounded by the work limits).

    Returns
    -------
    ArgumentPrincipleResult

    Raises
    ------
    ParameterError
        If the grid would need more than the frequency-point limit.
    ConsistencyError
        If the count does not close to an integer off the axis (a missed phase step: a bug).
    """
    lw, step, rel_min, stalled = axis_phase(orders, coefs, log_lo, log_hi, delays=delays, start=start)
    phi0 = math.atan2(0.0, coefs[-1])
    val0, _ = axis_values(orders, coefs, lw[:1], delays)
    first = math.remainder(float(math.atan2(val0[0].imag, val0[0].real)) - phi0, 2 * math.pi)
    phi_hi = phi0 + first + float(step.sum())
    asym = math.atan2(0.0, coefs[0]) + orders[0] * math.pi / 2
    phi_inf = phi_hi + math.remainder(asym - phi_hi, 2 * math.pi)
    z = orders[0] / 2 - (phi_inf - phi0) / math.pi
    # a zero exactly on a sampled axis point leaves the phase undefined there (z NaN): on the axis
    on_axis = bool(stalled or rel_min <= 1e-12 or not math.isfinite(z))
    n_rhp = int(round(z)) if math.isfinite(z) else 0
    require(on_axis or abs(z - n_rhp) <= 1e-6, f"the argument principle closes (winding {z:.6f}) for {label}")
    n_unstable = None if on_axis else n_rhp + (1 if zero_at_origin else 0)
    return ArgumentPrincipleResult(stable=bool(not on_axis and n_unstable == 0), n_unstable=n_unstable,
                                   zero_at_origin=bool(zero_at_origin), on_axis=on_axis, winding_count=float(z),
                                   omega_range=[float(log_lo / math.log(10)), float(log_hi / math.log(10))],
                                   n_points=int(lw.size))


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
    >>> r.stable == r.argument_principle.stable
    True
    """
    p = parse_fo_poly(poly)
    mat = matignon_test(p, max_degree=max_degree)
    arg = argument_principle_test(p)
    q = p.commensurate_order()
    if mat.applicable:
        stable, method = mat.stable, "matignon"
    else:
        stable, method = arg.stable, "argument-principle"
    return FOStabilityResult(poly=p, stable=bool(stable), method=method,
                             commensurate_order=None if q == 0 else q,
                             matignon=mat, argument_principle=arg)


def delayed_two_term_stability(den):
    """Exact verdict for ``c1 s^alpha + c0 exp(-tau s)``, ``0 < alpha < 2``, ``c0/c1 > 0``, or None.

    With ``a = c0/c1`` the delay-free ``s^alpha + a`` is stable (its roots have ``|arg s| = pi/alpha
    > pi/2``).  Zeros reach the axis only at ``w0 = a^(1/alpha)`` (where ``|s^alpha| = a``), at the
    delays ``tau_k = (pi (1 - alpha/2) + 2 k pi)/w0``, and always cross to the right
    (``Re ds/dtau = w0^2 alpha / (alpha^2 + tau^2 w0^2) > 0``): the quasi-polynomial is stable iff
    ``tau < tau_0 = pi (1 - alpha/2) / a^(1/alpha)``, with ``2 #{k : tau_k < tau}`` zeros in
    ``Re s > 0`` (Buslowicz 2008 for this family; for ``alpha = 1`` the classic ``a tau < pi/2``).
    This is the case the argument principle cannot grid (issue 28: ``s^0.1 + exp(-2.98 s)``
    balances its terms near 1 rad/s but reaches its asymptote only near 1e9 rad/s).

    Parameters
    ----------
    den : QuasiPoly
        A denominator; any other shape returns None.

    Returns
    -------
    dict or None
        ``stable``, ``n_unstable`` (None exactly at a crossing delay: a zero on the axis),
        ``tau_bound`` (``tau_0``), ``crossing_frequency`` (``w0``).
    """
    terms = den.terms
    if len(terms) != 2:
        return None
    (alpha, l1, c1), (beta, tau, c0) = terms
    if l1 != 0 or beta != 0 or tau <= 0 or not (0 < alpha < 2):
        return None
    a = c0 / c1
    if not a > 0:
        return None
    al, tau = float(alpha), float(tau)
    w0 = a ** (1.0 / al)
    tau0 = math.pi * (1.0 - al / 2.0) / w0
    period = 2.0 * math.pi / w0
    k = (tau - tau0) / period  # tau_k = tau0 + k period
    if abs(k - round(k)) * period <= 1e-12 * max(tau, tau0) and round(k) >= 0:
        return {"stable": False, "n_unstable": None, "tau_bound": tau0, "crossing_frequency": w0}
    crossed = 0 if tau < tau0 else int(math.floor(k)) + 1
    return {"stable": crossed == 0, "n_unstable": 2 * crossed, "tau_bound": tau0, "crossing_frequency": w0}
