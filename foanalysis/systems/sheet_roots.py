"""The zeros of an FO pseudo-polynomial on the principal sheet only, at a cost free of the degree in ``w``.

Matignon's test needs the roots of ``Q(w) = P(s)``, ``w = s^q``, but only those in the sector
``|arg w| < q pi`` (the principal sheet ``|arg s| < pi``) can be unstable: a handful, against the
``n`` roots of ``Q`` (``n = 1234`` for ``s^1.234 + 2 s^0.567 + 3``, ``q = 0.001``).  FOMCON rounds such
orders to 0.01 and solves a degree-123 companion eigenproblem; the exact degree-1234 one costs ~1e10
flops, Aberth's iteration on the sparse ``Q`` O(n^2) per sweep (0.3 s).  Here, in ``x = ln s`` (the
sheet is the strip ``|Im x| < pi`` and ``F(x) = sum_k c_k e^{a_k x}`` is entire):

1. **Count** the zeros in the strip by the argument principle on its boundary: the right side
   (``|s| = hi``, the top term dominates 4:1) turns by ``2 pi a_top``, the left one (``|s| = lo``, the
   constant dominates) by 0, and by conjugate symmetry the two sides of the cut turn alike, so
   ``N = a_top + (phi(inf) - phi(0)) / pi`` with ``phi(r) = arg P(r e^{-i pi})`` continued on a
   refined grid (phase steps below pi/4, as on the imaginary axis in
   :func:`foanalysis.systems.stability.argument_principle_test`).  Exact for any real orders; the
   sum closes to an integer within 1e-6 or the count is refused.
2. **Find** them by Newton's method on ``F`` (scaled by its largest term, so ``|s|^1234`` neither
   overflows nor underflows), started on the Newton polygon of ``log |c_k|`` against ``a_k``: each
   edge between orders ``a_i > a_j`` balances two terms, ``e^{(a_i - a_j) x} = -c_j / c_i``, whose
   solutions in the strip are the guesses (then, if zeros are missing, a 12 x 16 grid over the
   strip).  Distinct converged zeros in the strip must number ``N``; otherwise (a multiple zero,
   a zero on the cut, a missed basin) the caller falls back to all roots of ``Q``.

Cost: the phase scan (~1000 points of ``K`` terms) and ``~N x 30`` Newton steps, independent of
``n``: 1.5 ms for ``s^1.234 + 2 s^0.567 + 3`` (``benchmarks/bench_stability.py``).
"""
import math

__all__ = ["sheet_zero_count", "sheet_zeros", "upper_hull"]

# Newton on F(x): steps, and the relative residual |F| / sum |terms| a zero must reach.
_STEPS = 60
_RESIDUAL = 1e-9


def sheet_zero_count(orders, coefs):
    """Zeros of ``P(s) = sum c_k s^{a_k}`` on the principal sheet, with multiplicity, or None.

    Parameters
    ----------
    orders : sequence of float
        Decreasing, the last 0 (a factor ``s^amin`` split off), at least two terms.
    coefs : sequence of float
        Their non-zero coefficients.

    Returns
    -------
    int or None
        None when a zero sits on the cut (the phase there is undefined) or the count does not
        close to an integer.
    """
    from .stability import axis_phase, axis_values, dominance_range

    log_lo, log_hi = dominance_range(orders, coefs)
    lw, step, rel_min, stalled = axis_phase(orders, coefs, log_lo, log_hi, angle=-math.pi)
    if stalled or rel_min <= 1e-12:
        return None
    phi0 = math.atan2(0.0, coefs[-1])
    val0, _ = axis_values(orders, coefs, lw[:1], angle=-math.pi)
    first = math.remainder(float(math.atan2(val0[0].imag, val0[0].real)) - phi0, 2 * math.pi)
    phi_hi = phi0 + first + float(step.sum())
    asym = math.atan2(0.0, coefs[0]) - orders[0] * math.pi
    phi_inf = phi_hi + math.remainder(asym - phi_hi, 2 * math.pi)
    n = orders[0] + (phi_inf - phi0) / math.pi
    if not math.isfinite(n) or abs(n - round(n)) > 1e-6:
        return None
    return int(round(n))


def upper_hull(points):
    """The upper convex hull of ``(x, y, ...)`` tuples by increasing ``x`` (monotone chain): the
    Newton polygon of ``log |c_k|`` against the orders.

    Parameters
    ----------
    points : iterable of tuple
        ``(x, y, ...)``; items past the second ride along (e.g. the coefficient's sign).

    Returns
    -------
    list of tuple
        The hull's vertices by increasing ``x``.
    """
    hull = []
    for p in sorted(points):
        while len(hull) >= 2 and (hull[-1][0] - hull[-2][0]) * (p[1] - hull[-2][1]) \
                >= (hull[-1][1] - hull[-2][1]) * (p[0] - hull[-2][0]):
            hull.pop()
        hull.append(p)
    return hull


def _newton_polygon_guesses(orders, coefs):
    """Starting points ``x = ln s`` in (and just beyond) the strip, one per balance of two hull terms."""
    import numpy as np

    hull = upper_hull(zip(orders, np.log(np.abs(coefs)), np.sign(coefs)))
    x = []
    for (a0, l0, s0), (a1, l1, s1) in zip(hull[:-1], hull[1:]):
        m = a1 - a0
        base = math.pi if s0 == s1 else 0.0  # arg(-c_j / c_i)
        # Im x = (base + 2 pi k) / m inside |Im x| < pi, and one k beyond each end (a zero near
        # the cut may come from a guess just outside)
        k = np.arange(math.floor((-math.pi * m - base) / (2 * math.pi)) - 1,
                      math.ceil((math.pi * m - base) / (2 * math.pi)) + 2)
        x.append((l0 - l1) / m + 1j * (base + 2 * math.pi * k) / m)
    return np.concatenate(x)


def _newton(orders, coefs, x):
    """Newton's method on ``F(x) = sum c_k e^{a_k x}``, all starts at once; returns (x, residual)."""
    import numpy as np

    a = np.asarray(orders, dtype=float)
    logc = np.log(np.abs(np.asarray(coefs, dtype=float)))
    sign = np.sign(np.asarray(coefs, dtype=float))

    def scaled(x):
        e = a * x[:, None] + logc
        e = e - e.real.max(axis=1, keepdims=True)
        terms = sign * np.exp(e)
        return terms.sum(axis=1), (terms * a).sum(axis=1), np.abs(terms).sum(axis=1)

    with np.errstate(all="ignore"):
        for _ in range(_STEPS):
            f, df, size = scaled(x)
            dx = f / df
            dx = np.where(np.isfinite(dx), dx, 0.0)
            x = x - dx
            if np.all(np.abs(dx) <= 1e-15 * np.maximum(1.0, np.abs(x))):
                break
        f, _, size = scaled(x)
    return x, np.abs(f) / size


def sheet_zeros(orders, coefs):
    """The zeros ``x = ln s`` of ``P`` on the principal sheet (``|Im x| < pi``), or None (module docstring).

    Parameters
    ----------
    orders : sequence of float
        Decreasing, the last 0, at least two terms.
    coefs : sequence of float
        Their non-zero coefficients.

    Returns
    -------
    ndarray of complex or None
        The zeros in ``x = ln s``, each once; None when they could not all be found (the caller
        then solves for every root of ``Q``).
    """
    import numpy as np

    n = sheet_zero_count(orders, coefs)
    if n is None:
        return None
    if n == 0:
        return np.zeros(0, dtype=complex)
    guesses = _newton_polygon_guesses(orders, coefs)
    found = []
    for round_ in range(2):
        if round_:
            # a second chance: a grid over the strip across the polygon's moduli (a zero whose
            # basin no balance of two terms reaches, where three or more terms are comparable)
            re = np.linspace(guesses.real.min() - 1.0, guesses.real.max() + 1.0, 12)
            im = np.linspace(-0.97 * math.pi, 0.97 * math.pi, 16)
            guesses = (re[:, None] + 1j * im[None, :]).ravel()
        x, res = _newton(orders, coefs, guesses)
        for z in x[np.isfinite(x) & (res < _RESIDUAL) & (np.abs(x.imag) < math.pi)]:
            if all(abs(z - w) > 1e-7 * max(1.0, abs(w)) for w in found):
                found.append(z)
        if len(found) == n:
            return np.array(found, dtype=complex)
    return None
