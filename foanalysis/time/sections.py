"""Well-conditioned time stepping: a commensurate system as a cascade of low-order sections in ``lambda = s^q``.

Every time-stepping scheme here (Grunwald-Letnikov, Lubich's BDF-p) replaces ``s^a`` by a discrete
operator ``delta^a`` whose generating functions multiply exactly (``delta^a delta^b = delta^(a+b)``),
so the scheme of ``N(s)/D(s)`` with ``D = a_n prod_i (lambda - p_i)``, ``lambda = s^q``, IS the cascade
of the schemes of its factors: the same discrete solution.  Computed from the expanded form
``sum_k a_k dt^(-k q) w^(k q)``, it is not: the Toeplitz column then holds numbers of size
``dt^-n`` whose rounding moves an ``m``-fold discrete root by ``eps^(1/m)``, more than the step
itself for ``1/(s+1)^6`` at ``dt = 1e-3`` (the recursion then grows as ``1e40``).  A cascade of
first-order sections in ``lambda`` (poles and zeros by ``numpy.roots`` on the
polynomial in ``lambda``, each zero paired with its nearest pole) keeps every section's
coefficients of size ``dt^-q`` and its root exact to round-off.  A multiple root, which
``numpy.roots`` returns as a cluster ``eps^(1/m)`` wide, is recognised (:func:`multiple_roots`) and
its ``m`` equal sections share one solve for their kernel, then cost one FFT convolution each.
Where every pole is stable for the scheme (:func:`contour_applies`), the whole cascade is instead one
kernel, computed from its generating function on a circle (:func:`contour_kernel`), and one FFT
convolution: no Toeplitz solve at all, whatever the number of distinct poles.

An integer-order system is factored in ``s`` itself, down to first-order recursions: each pole
``p`` gives the scheme's polynomial ``delta_p(zeta)/dt - p`` in the shift ``zeta`` (degree p of the
BDF-p scheme), whose roots ``zeta_r`` give the recursions ``y_n = x_n + y_(n-1)/zeta_r``
(``scipy.signal.lfilter``, O(N), complex).  A second-order section in direct form would not do:
two close poles (a double pole split by round-off) put two roots within ``dt |p1 - p2|`` of each
other near ``zeta = 1``, and their rounding then grows like ``eps N^2`` (measured: 9e-7 on
``1/(s+1)^6`` with BDF3 at ``dt = 1e-4``).  Fractional sections are full-memory Toeplitz solves
(O(N log^2 N) each).  Systems of degree above
:data:`MAX_SECTION_DEGREE` in ``lambda`` (incommensurate orders such as ``s^1.798``, q = 1/500) are
stepped in the expanded form, which the result states (:meth:`Realisation.describe`) and the
step-doubling error estimate of :mod:`foanalysis.time.responses` checks.
"""
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..errors import ParameterError
from ..systems.quasipoly import fraction_gcd

__all__ = ["MAX_SECTION_DEGREE", "BDF_POLYNOMIALS", "EXPANDED_SHARE", "MULTIPLE_ROOT_TOL", "SCHEME_SECTOR",
           "CONTOUR_MAX_AMPLIFICATION", "Realisation", "realise", "solve_realisation", "multiple_roots", "factor_roots",
           "pole_groups", "group_output", "expanded_roundoff", "contour_applies", "contour_kernel"]

# Degree in lambda = s^q up to which a system is factored (numpy.roots is backward stable there;
# beyond, the w-polynomial of an incommensurate system is long and sparse and its roots mostly lie
# on the non-principal sheets).
MAX_SECTION_DEGREE = 64


@dataclass(frozen=True)
class Realisation:
    """How a pseudo-polynomial ratio ``num/den`` is stepped.

    Attributes
    ----------
    q : Fraction
        Base order, ``lambda = s^q``.
    num, den : tuple of (Fraction, float)
        The pseudo-polynomials' terms (order, coefficient), for the expanded form.
    zeros, poles : ndarray of complex or None
        Roots in ``lambda`` of the numerator and denominator, one first-order section per pole
        (a multiple pole as exactly equal values, :func:`multiple_roots`); None for the expanded form.
    gain : float
        Ratio of their leading coefficients in ``lambda``.
    roundoff : float or None
        Where a fractional system is stepped in expanded form because it is well conditioned at
        this step: the bound of :func:`expanded_roundoff` that allowed it.
    """

    q: Fraction
    num: tuple
    den: tuple
    zeros: object = None
    poles: object = None
    gain: float = 1.0
    roundoff: object = None  # the expanded form's round-off bound, where it was judged small enough

    @property
    def sectioned(self):
        return self.poles is not None

    def describe(self):
        """One line: ``"3 first-order recursion(s) in s"``, ``"5 first-order section(s) in s^(4/5) (1
        distinct pole(s))"`` or ``"expanded form (degree 899 in s^(1/500))"``."""
        q = str(self.q) if self.q.denominator == 1 else f"({self.q})"
        if self.sectioned and self.q == 1:
            return f"{len(self.poles)} first-order recursion(s) in s"
        if self.sectioned:
            distinct = len(set(complex(p) for p in self.poles))  # a multiple pole's sections share one solve
            more = f" ({distinct} distinct pole(s))" if distinct < len(self.poles) else ""
            return f"{len(self.poles)} first-order section(s) in s^{q}{more}"
        degree = int(self.den[0][0] / self.q) if self.q else 0
        if self.roundoff is not None:
            return f"expanded form (degree {degree} in s^{q}; well conditioned at this step: round-off bound {self.roundoff:.1e})"
        return f"expanded form (degree {degree} in s^{q})"


def _dense(terms, q, degree):
    """Coefficients of ``sum c lambda^(a/q)``, descending powers of ``lambda``, length ``degree + 1``."""
    out = np.zeros(degree + 1)
    for a, c in terms:
        out[degree - int(a / q)] += c
    return out


# A fractional system keeps the expanded form (one Toeplitz solve instead of one per pole or pair)
# when the round-off bound of :func:`expanded_roundoff` is at most this fraction of the scheme's own
# error scale ``(dt w)^p``, ``w`` the modulus of its SLOWEST root in s (a fast pole would allow a
# large share while the response is set by slow, clustered ones: (s^0.8+1)^3 (s^0.8+100) with BDF3
# lost 100x).  The bound is of the order of the measured round-off (0.1x .. 2x of it), so the
# round-off stays within a few per cent of the truncation error.
EXPANDED_SHARE = 0.1


def expanded_roundoff(den, dt, scheme="gl"):
    """Bound on the relative round-off of stepping ``den`` in its expanded form: ``eps S / min |D|``.

    The expanded Toeplitz column ``sum_k a_k dt^-alpha_k w^(alpha_k)`` is rounded relative to its
    largest terms, ``S = sum_k |a_k| (c_p / dt)^alpha_k`` on the unit circle (``c_p = max |delta_p|``:
    2 for GL, 4 for BDF2, 6.37 for BDF3), against the scheme's symbol ``D(delta_p(e^{i theta})/dt)``,
    whose smallest modulus over the circle sets how far the rounding moves the discrete roots.
    ``1/(s+1)^6`` at dt = 1e-3 (GL): 1.4e4 (the expanded form diverges); ``0.8 s^2.2 + 0.5 s^0.9 + 1``:
    1.5e-8 (it agrees with the sections to 1.1e-9); ``(s^0.8+1)^5``: 3.6e-3 (off by 3e-5).  A bound
    of the order of the actual round-off, not a strict one (measured 0.1x to 2x of it).

    Parameters
    ----------
    den : FOPoly
        The denominator.
    dt : float
        Step, > 0.
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}
    """
    p = 1 if scheme == "gl" else int(scheme[-1])
    coef = np.array(BDF_POLYNOMIALS[p])
    theta = np.pi * np.concatenate((10.0 ** np.linspace(-7, 0, 400), [1.0]))
    zeta = np.exp(1j * theta)
    symbol = np.polyval(coef[::-1], zeta) / dt  # delta_p(zeta)/dt
    c_p = float(np.max(np.abs(np.polyval(coef[::-1], zeta))))
    big = sum(abs(c) * (c_p / dt) ** float(o) for o, c in den.terms)
    with np.errstate(all="ignore"):
        smallest = float(np.min(np.abs(den(symbol))))
    return float(np.finfo(float).eps * big / smallest) if smallest > 0 else float("inf")


def realise(num, den, max_degree=MAX_SECTION_DEGREE, dt=None, scheme="gl"):
    """The realisation of ``num/den`` that the stepping schemes run (module docstring).

    Parameters
    ----------
    num, den : FOPoly
        Pseudo-polynomials, ``den`` of the higher order.
    max_degree : int
        Largest degree of ``den`` in ``lambda = s^q`` that is factored.
    dt : float, optional
        The step: given, a fractional system whose expanded form is well conditioned at it
        (:func:`expanded_roundoff` at most :data:`EXPANDED_SHARE` of ``(dt w)^p``, ``w`` its slowest
        root in s) keeps that form,
        one solve instead of one per pole or conjugate pair.
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}
        The scheme, for that judgement.

    Returns
    -------
    Realisation
    """
    q = fraction_gcd([o for o, _ in num.terms] + [o for o, _ in den.terms])
    if q.denominator == 1 or q == 0:
        q = Fraction(1)  # an integer-order system (or a constant): factored in s, first-order recursions
    nd, nn = int(den.degree / q), int(num.degree / q)
    if nd > max_degree:
        return Realisation(q, num.terms, den.terms)
    dc, nc = _dense(den.terms, q, nd), _dense(num.terms, q, nn)
    with np.errstate(all="ignore"):
        zeros, poles = np.roots(nc), np.roots(dc)
        poles = multiple_roots(dc, poles)  # an m-fold pole as m equal sections: one kernel (_fractional_cascade)
    if not (np.all(np.isfinite(poles)) and np.all(np.isfinite(zeros))):
        return Realisation(q, num.terms, den.terms)
    if dt is not None and q != 1 and nd > 1:
        p = 1 if scheme == "gl" else int(scheme[-1])
        slowest = float(np.min(np.abs(poles))) ** (1.0 / float(q)) if poles.size else 0.0
        bound = expanded_roundoff(den, dt, scheme)
        if bound <= max(1e-12, EXPANDED_SHARE * (dt * slowest) ** p):
            return Realisation(q, num.terms, den.terms, roundoff=bound)
    return Realisation(q, num.terms, den.terms, zeros, poles, nc[0] / dc[0])


# A cluster of roots is one multiple root when the Taylor coefficients b_0 .. b_(m-1) of the polynomial
# at its centre are at most this many times their rounding bound n eps sum_k |a_k| C(k,j) |c|^(k-j).
# Measured on multiple roots of rounded coefficients (multiplicity 2..8, real and complex, with other
# roots): 0.01 .. 2;
# on the distinct pair (lambda+1)(lambda+1+d): 94 at d = 1e-6, 9e5 at d = 1e-4, 1.0 at d = 1e-7 (merged,
# which moves the polynomial by d^2/4 = 2.5e-15: below its own round-off).
MULTIPLE_ROOT_TOL = 8.0


def _taylor(coef, c):
    """``(b_j, bound_j)`` for ``j = 0, 1, ..``: Taylor coefficients ``P^(j)(c)/j!`` of ``coef`` (descending) at ``c``.

    Repeated synthetic division by ``lambda - c`` (a generator: one O(n) division per coefficient);
    the same recursion on ``|a_k|`` and ``|c|`` gives ``sum_k |a_k| C(k,j) |c|^(k-j)``, the scale of
    their rounding.  A bound local to ``c`` (not the norm of the coefficients), so that a cluster of
    small roots is judged on its own scale.
    """
    a, ab = [complex(x) for x in coef], [abs(x) for x in coef]
    while a:
        qa, qb = [a[0]], [ab[0]]
        for x, xb in zip(a[1:], ab[1:]):
            qa.append(x + c * qa[-1])
            qb.append(xb + abs(c) * qb[-1])
        yield qa[-1], qb[-1]
        a, ab = qa[:-1], qb[:-1]


def _multiple_root(coef, c, m):
    """The ``m``-fold root of ``coef`` near ``c`` to round-off, or None (b_0 .. b_(m-1) above their bounds).

    Tried at the cluster's mean, then at up to two Newton steps on ``P^(m-1)``, whose root the
    ``m``-fold one is, and simple: a third root near the cluster (``(lambda+1)^2 (lambda+1.001)``)
    makes the mean of the pair 4e-10 off, which the step brings to round-off.  Off by ``d``, the
    centre gives ``b_j ~ b_m C(m,j) d^(m-j)``: if one of ``b_0 .. b_(m-3)`` fails, ``d`` is not
    small and the cluster is not one root; the test stops there, O(n) per coefficient (the
    hierarchy of a degree-64 polynomial has dozens of clusters that are not).
    """
    tol = MULTIPLE_ROOT_TOL * len(coef) * np.finfo(float).eps
    for _ in range(3):
        b, fails = [], False
        for j, (bj, bound) in zip(range(m + 1), _taylor(coef, c)):  # b_0 .. b_m (m <= degree)
            b.append(bj)
            if j < m and not abs(bj) <= tol * bound:  # (a NaN fails)
                if j < m - 2:
                    return None
                fails = True
        if not fails:
            return c
        if b[m] == 0:
            return None
        c = c - b[m - 1] / (m * b[m])
    return None


def multiple_roots(coef, roots):
    """The roots with every cluster that is a multiple root replaced by its mean, ``m`` times.

    ``numpy.roots`` returns an ``m``-fold root as ``m`` roots spread by ``eps^(1/m)`` around it
    (7e-4 for ``(lambda + 1)^5``).  Each section is then exact to its own root, the cascade to the
    polynomial, but the sections all differ: one Toeplitz solve each (complex for the spurious
    pairs), 3x the expanded form's cost on ``1/(s^0.8+1)^5``.  Replaced by their mean (which
    rounding does not spread: the sum of the cluster is well conditioned), the ``m`` sections are
    equal and :func:`_fractional_cascade` solves for one kernel and convolves.  A cluster is merged
    only where the polynomial has the multiple root to round-off (:data:`MULTIPLE_ROOT_TOL`): the
    merged factorisation is then as exact as the split one, and two genuinely distinct close roots
    stay apart.  Candidate clusters are the single-linkage hierarchy of the roots, tried from the
    largest down (a cluster that is not one root is split at its widest gap).

    Parameters
    ----------
    coef : ndarray
        The polynomial's coefficients, descending powers, real.
    roots : ndarray of complex
        Its roots (``numpy.roots``), conjugates paired.

    Returns
    -------
    ndarray of complex
        The roots, in their order, multiple ones as exactly equal values (conjugate clusters as
        exact conjugates, a cluster about the real axis real); the input where the result would not
        be conjugate-symmetric.
    """
    import math

    roots = np.asarray(roots, dtype=complex)
    if roots.size < 2 or not np.all(np.isfinite(roots)):
        return roots
    out = roots.copy()

    def visit(node):
        idx, children = node
        if children is None:
            return
        # fsum: a conjugate cluster's mean is exactly the conjugate, a self-conjugate one's exactly real
        c = _multiple_root(coef, complex(math.fsum(roots[idx].real), math.fsum(roots[idx].imag)) / len(idx), len(idx))
        if c is not None:
            out[idx] = c
            return
        for child in children:
            visit(child)

    visit(_single_linkage(roots))
    if not np.array_equal(np.sort_complex(out), np.sort_complex(out.conj())):
        return roots  # (ties in the hierarchy broke the symmetry: keep numpy's roots)
    return out


def _single_linkage(points):
    """The single-linkage hierarchy of complex points: ``(indices, (left, right) or None)``, nested.

    Kruskal on all pairs (at most 64 points here); scipy.cluster would cost 24 ms of import.
    """
    n = len(points)
    parent = list(range(n))
    node = {i: ([i], None) for i in range(n)}

    def find(i):
        while parent[i] != i:
            parent[i] = i = parent[parent[i]]  # (path halving)
        return i

    rows, cols = np.triu_indices(n, 1)
    for k in np.argsort(np.abs(points[rows] - points[cols]), kind="stable"):
        a, b = find(int(rows[k])), find(int(cols[k]))
        if a != b:
            parent[b] = a
            node[a] = (node[a][0] + node[b][0], (node[a], node.pop(b)))
            if len(node) == 1:
                break
    return node[find(0)]


# delta_p(zeta) = sum_{j=1..p} (1 - zeta)^j / j, ascending powers of the shift zeta (BDF-p; p = 1: GL)
BDF_POLYNOMIALS = {1: (1.0, -1.0), 2: (1.5, -2.0, 0.5), 3: (11.0 / 6.0, -3.0, 1.5, -1.0 / 3.0)}


def factor_roots(root, dt, p):
    """``(c, rho)``: ``delta_p(zeta)/dt - root = c prod_r (1 - zeta/rho_r)``.

    Parameters
    ----------
    root : complex
        A pole or zero of the system.
    dt : float
        Step, > 0.
    p : {1, 2, 3}
        BDF order (1: Grunwald-Letnikov).
    """
    poly = np.array(BDF_POLYNOMIALS[p], dtype=complex) / dt
    poly[0] -= root
    rho = np.roots(poly[::-1])
    return poly[0], rho


def _integer_cascade(real, f, dt, p):
    """First-order recursions of an integer-order realisation (module docstring), real output.

    A zero's factor ``delta_p(zeta)/dt - z`` is applied as it stands, a finite filter of degree p
    (its constant term vanishes at ``z = delta_p(0)/dt``: then it is a shift, not a root at 0); a
    pole's factor as its first-order recursions.
    """
    from scipy.signal import lfilter

    y = np.asarray(f, dtype=complex) * real.gain
    zeros = list(real.zeros)
    for k, root in enumerate(real.poles):
        cp, rho_p = factor_roots(root, dt, p)
        _check_leading(np.array([cp]), dt, "gl" if p == 1 else "lubich")
        if k < len(zeros):
            # interleaved: every stage a proper factor, bounded on its own
            zpoly = np.array(BDF_POLYNOMIALS[p], dtype=complex) / dt
            zpoly[0] -= zeros[k]
            y = lfilter(zpoly, [1.0], y)
        y = y / cp
        for r in rho_p:
            y = lfilter([1.0], [1.0, -1.0 / r], y)
    return y.real


def solve_realisation(real, f, dt, scheme="gl", method="fast"):
    """``y = T(A)^-1 T(B) f`` of the realisation: the scheme's samples of ``num/den`` driven by ``f``.

    Parameters
    ----------
    real : Realisation
        From :func:`realise`.
    f : ndarray, shape (N,)
        The scheme's right-hand side (the input samples, with a starting correction for Lubich).
    dt : float
        Step, > 0.
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}
    method : {"fast", "recursive"}
        Toeplitz solve of the full-memory sections: O(N log^2 N), or the O(N^2) reference recursion.

    Raises
    ------
    ParameterError
        If ``dt`` makes the leading coefficient of a section (or of the expanded denominator) vanish.
    """
    from .convolution import causal_convolve, recursive_solve, toeplitz_solve
    from .weights import system_sequence

    n = f.size
    solve = toeplitz_solve if method == "fast" else recursive_solve
    if not real.sectioned:
        A = system_sequence([(c, float(o)) for o, c in real.den], n, dt, scheme)[0]
        B = system_sequence([(c, float(o)) for o, c in real.num], n, dt, scheme)[0]
        _check_leading(A, dt, scheme)
        return solve(A / A[0], causal_convolve(B / A[0], f, n))
    if real.q == 1:
        return _integer_cascade(real, f, dt, 1 if scheme == "gl" else int(scheme[-1]))
    return _fractional_cascade(real, f, dt, scheme, solve, kernels=method == "fast")


def pole_groups(zeros, poles):
    """Pole groups of the cascade, each with the zeros it takes: ``[(poles, zeros)]``.

    A real pole, or a conjugate pair whose imaginary part is not below 1e-6 of its modulus (one
    complex solve serves both: for a real input the conjugate section's output is the conjugate);
    the poles of a pair closer to the real axis (a double real pole split by round-off) go alone,
    one complex section each.  Conjugate zero pairs go to pole pairs, real zeros to real poles or
    pairs, nearest first; zeros left over go to the lone sections.

    Parameters
    ----------
    zeros, poles : sequence of complex
        Roots in ``lambda`` of the numerator and the denominator (conjugates paired).
    """
    poles = list(poles)
    real_p = [p for p in poles if p.imag == 0]
    upper = [p for p in poles if p.imag > 0]
    groups = []
    lone = []
    for p in upper:
        if abs(p.imag) >= 1e-6 * abs(p):
            groups.append([[p, p.conjugate()], []])
        else:
            lone += [p, p.conjugate()]
    groups += [[[p], []] for p in real_p]
    zeros = sorted(zeros, key=lambda z: (abs(z.imag) > 0, abs(z)))
    rest = []
    for z in [z for z in zeros if z.imag >= 0]:
        pair = z.imag > 0
        free = [g for g in groups if len(g[1]) + (2 if pair else 1) <= len(g[0])
                and not (pair and len(g[0]) == 1) and not (len(g[0]) == 2 and g[1] and g[1][0].imag != 0)]
        if not free:
            rest += [z, z.conjugate()] if pair else [z]
            continue
        g = min(free, key=lambda g: abs(g[0][0] - z))
        g[1] += [z, z.conjugate()] if pair else [z]
    lone_groups = [[[p], []] for p in lone]
    # zeros without a group: one to each lone section, then to real single poles still free, and a
    # last resort (a complex zero with only real poles left) the plain complex cascade
    for z in rest:
        free = [g for g in lone_groups + groups if len(g[0]) == 1 and not g[1]]
        if free:
            free[0][1].append(z)
        else:
            lone_groups.append([[], [z]])
    return groups + lone_groups


def _fractional_cascade(real, f, dt, scheme, solve, kernels=True):
    """First-order sections in ``lambda = s^q``: ``(lambda - z)/(lambda - p) = 1 + (p - z)/(lambda - p)``.

    Each section is one Toeplitz solve with the column ``dt^-q w^(q) - p delta_0``: its roots are
    the pole's own, exact to round-off, and its kernel grows no faster than ``t^(q-1)`` (a
    second-order section in ``lambda`` grows like ``t^(2q-1)`` and its solve loses that factor: 1e-5
    on ``1/((s^1.5+1)(s^1.5+2)(s^1.5+0.5))`` with BDF3 at dt = 1e-3, against 3e-10 here).  A real
    pole is a real solve; a conjugate pair one complex solve, ``y = x + 2 Re(r v)`` with the pair's
    residue ``r`` (:func:`pole_groups`).

    With ``kernels``, the sections of a multiple pole (equal values, :func:`multiple_roots`) share one
    solve: the section's kernel ``g = T(W - p)^-1 e_0`` by the stable solve, then each of the ``m``
    sections is one FFT convolution with it (its spectrum computed once; measured 1/40 of a solve
    at N = 1e4, 1/7 at 1e5).  ``1/(s^0.8+1)^5``: one real solve and five convolutions instead of
    three solves, two of them complex.  The convolution's round-off, ``eps ||g||_1 ||x||``, is that
    of the solve's own FFT corrections (measured against the O(N^2) recursion: no worse than the
    cascade of solves, to a factor 2).  And where :func:`contour_applies`, the whole cascade's kernel
    comes from its generating function (:func:`contour_kernel`) and there is no solve at all.
    Without (the O(N^2) reference), every section is its own recursion.
    """
    from collections import Counter

    from .convolution import causal_convolve, kernel_convolver
    from .weights import system_sequence

    n = f.size
    if kernels and contour_applies(real, scheme, n):  # the whole cascade as one kernel: no solve
        return causal_convolve(contour_kernel(real, n, dt, scheme), np.asarray(f, dtype=float), n)
    W = system_sequence([(1.0, float(real.q))], n, dt, scheme)[0]  # the column of lambda itself
    groups = pole_groups(real.zeros, real.poles)
    repeats = Counter(complex(poles[0]) for poles, _ in groups if poles)
    kernel = {}

    def section(p, x):
        A = W.astype(complex) if p.imag else W.copy()
        A[0] -= p if p.imag else p.real
        _check_leading(A, dt, scheme)
        if not (kernels and repeats[complex(p)] > 1):
            return solve(A / A[0], x / A[0])
        if complex(p) not in kernel:
            impulse = np.zeros(n, dtype=A.dtype)
            impulse[0] = 1.0 / A[0]
            kernel[complex(p)] = kernel_convolver(solve(A / A[0], impulse), n)
        return kernel[complex(p)](x)

    y = np.asarray(f, dtype=float) * real.gain
    for poles, zeros in groups:
        if poles:
            y = group_output(poles, zeros, y, section(poles[0], y))
        else:  # a zero without a pole of its own (see pole_groups): multiply by (lambda - z)
            B = W.astype(complex)
            B[0] -= zeros[0]
            y = causal_convolve(B, y, n)
    return np.real(y)


# |arg delta_p(zeta)| <= SCHEME_SECTOR[p] over the closed unit disc |zeta| <= 1 (delta_p the scheme's
# generating polynomial, p = 1: GL).  GL and BDF2 are A-stable: pi/2 (approached at zeta -> 1); BDF3 is
# A(86.03 deg)-stable: pi - 86.03 deg, the maximum of |arg delta_3(e^(i theta))| over 2e6 points of the
# circle (at theta = 0.9386; the harmonic function arg delta_p takes its extremes on the circle).
SCHEME_SECTOR = {1: np.pi / 2, 2: np.pi / 2, 3: 1.640044588595305}

# The kernel's samples are its circle's samples times rho^-n: at most this amplification of their
# round-off (rho^-N) is accepted (eps times it: 2.2e-12), else the sections' solves are kept.
CONTOUR_MAX_AMPLIFICATION = 1e4
_CONTOUR_OVERSAMPLING = 8  # M = 8 N points on the circle


def _contour_radius(real, n):
    """``(M, log rho)`` of :func:`contour_kernel` for ``n`` samples (its docstring gives the argument)."""
    from collections import Counter

    from scipy.fft import next_fast_len

    m = next_fast_len(_CONTOUR_OVERSAMPLING * n, real=True)
    poles = list(real.poles)
    multiplicity = max(Counter(complex(p) for p in poles).values()) if poles else 1
    beta = max(float(real.q) * (len(poles) - len(real.zeros)) - 1.0, multiplicity - 1.0, 0.0)
    return m, -(np.log(1.0 / np.finfo(float).eps) + beta * np.log1p(m / n)) / m


def contour_applies(real, scheme, n):
    """Whether :func:`contour_kernel` computes the cascade's kernel here (else: one solve per section).

    It needs the kernel's generating function analytic on the closed disc ``|zeta| <= rho`` and the
    kernel not growing exponentially: no discrete pole, no root of ``W(zeta) = p_k``, in the closed unit
    disc.  ``W(zeta) = (delta_p(zeta)/dt)^q`` maps that disc into the sector ``|arg W| <= q theta_p``
    (:data:`SCHEME_SECTOR`: ``pi/2`` for GL and BDF2, ``pi - 86.03 deg`` for BDF3), so a pole with
    ``|arg p_k| > q theta_p`` is never reached: stable for the scheme at every step.  That is sufficient,
    not necessary: a pole inside the sector (a continuous-time stable pole of BDF3 within
    ``q 3.97 deg`` of the boundary, a pole at 0, any pole for ``q theta_p >= pi``) may still be stable
    for the scheme at a given step, or not; those keep the solves, which give the scheme's samples
    either way.  Also kept: a kernel that may grow so fast (a high multiplicity or pole excess) that
    the radius needed against aliasing would amplify round-off more than
    :data:`CONTOUR_MAX_AMPLIFICATION`.

    Parameters
    ----------
    real : Realisation
        A sectioned fractional realisation (:func:`realise`).
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}
    n : int
        Samples wanted.
    """
    if not real.sectioned or real.q == 1 or len(real.poles) == 0:
        return False
    sector = float(real.q) * SCHEME_SECTOR[1 if scheme == "gl" else int(scheme[-1])]
    if not all(p != 0 and abs(np.angle(p)) > sector for p in real.poles):
        return False
    _, log_rho = _contour_radius(real, n)
    return -log_rho * n <= np.log(CONTOUR_MAX_AMPLIFICATION)


def contour_kernel(real, n, dt, scheme):
    """The cascade's kernel ``g_0 .. g_(n-1)``, ``y = g * f``, from its generating function on a circle.

    The scheme's samples are ``y = g * f`` with ``g``'s generating function
    ``G(zeta) = gain prod_k (W - z_k) / prod_k (W - p_k)``, ``W(zeta) = (delta_p(zeta)/dt)^q`` the
    generating function of the column of ``lambda = s^q`` (:func:`foanalysis.time.weights.system_sequence`;
    its Taylor coefficients ARE that column: Lubich's weights are the series of the principal power
    ``c^q (1 - zeta)^q prod_r (1 - zeta/r)^q`` of ``delta_p = c (1 - zeta) prod_r (1 - zeta/r)``, ``|r| > 1``,
    and the starting correction is in ``f``, not in the column).  ``G`` is evaluated pointwise in
    factored form at ``zeta_j = rho e^(-2 pi i j / M)``, ``M = 8 n``, where every factor is a few
    roundings from exact (``1 - zeta`` formed without cancellation, the powers from ``log |.|`` and
    ``atan2``); one inverse real FFT gives ``rho^n g_n`` up to aliasing, ``sum_(k >= 1) g_(n + kM)
    rho^(kM)``.  So: no Toeplitz solve, one FFT of ``M`` points for all the sections at once (Lubich's
    FFT evaluation of convolution-quadrature weights).

    Error: aliasing is below ``eps max|g|`` when ``rho^M = eps / (1 + M/n)^beta``, ``beta`` the kernel's
    growth exponent beyond ``n`` (``|g_m| <~ (m/n)^beta max|g|``: ``t^(q (n_p - n_z) - 1)`` while the
    response rises, ``t^(m-1)`` for an ``m``-fold pole); the round-off of the FFT, ``~eps max|G|``, is
    amplified by ``rho^-n <= rho^-N = (eps^-1 9^beta)^(1/8)``: 90 for a first-order section in
    ``lambda = s^q``, ``q <= 1``, 700 for ``beta = 6.6``, so ``eps^(7/8)`` relative at worst
    (:data:`CONTOUR_MAX_AMPLIFICATION` caps it).  Measured against an extended-precision (80-bit)
    recursion with the exact column, N = 2000, 1476 cases over q = 0.3 .. 1.9, GL and BDF1-3,
    dt = 0.1 .. 1e-4, real, repeated and complex poles (down to 0.001 rad outside the sector) and zeros:
    at most 5.7e-13 of max|y|, where the double recursion
    (:func:`~foanalysis.time.convolution.recursive_solve`) was off by up to 1.2e-9 and the solves by up
    to 6.6e-7, both at q = 1.9 (the rounding of the column, ``n eps`` relative at index ``n``, which
    ``W`` does not have).  Requires :func:`contour_applies` (a stable discrete kernel).

    Parameters
    ----------
    real : Realisation
        A sectioned fractional realisation.
    n : int
        Samples.
    dt : float
        Step, > 0.
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}

    Returns
    -------
    ndarray, shape (n,)
        Real.
    """
    from scipy.fft import irfft

    from .weights import generating_factor_roots

    m, log_rho = _contour_radius(real, n)
    rho = np.exp(log_rho)
    half = np.arange(m // 2 + 1, dtype=float) * (np.pi / m)  # theta/2, theta = 2 pi j / M
    s, c = np.sin(half), np.cos(half)
    # 1 - zeta = (1 - rho) + 2 rho sin^2(theta/2) + i rho sin(theta): log |.| + i arg, principal
    re, im = -np.expm1(log_rho) + 2.0 * rho * s * s, 2.0 * rho * s * c
    log_w = 0.5 * np.log(re * re + im * im) + 1j * np.arctan2(im, re)
    lead, roots = generating_factor_roots(1 if scheme == "gl" else int(scheme[-1]))
    if roots:
        zeta = rho * ((1.0 - 2.0 * s * s) - 2j * s * c)
        for r in roots:  # 1 - zeta/r, |zeta/r| < 0.6: no cancellation
            x = 1.0 - zeta / r
            log_w += 0.5 * np.log(x.real * x.real + x.imag * x.imag) + 1j * np.angle(x)
    q = float(real.q)
    W = (lead / dt) ** q * np.exp(q * log_w)
    G = np.full(W.shape, complex(real.gain))
    zeros, poles = list(real.zeros), list(real.poles)
    for k in range(0, max(len(poles), len(zeros)), 8):  # a ratio per 8 factors: no overflow, one division each
        num, den = np.ones_like(W), np.ones_like(W)
        for z in zeros[k: k + 8]:
            num *= W - z
        for p in poles[k: k + 8]:
            den *= W - p
        G *= num / den
    return irfft(G, m)[:n] * np.exp(-log_rho * np.arange(n))


def group_output(poles, zeros, x, v):
    """The output of one pole group of :func:`pole_groups` from its input ``x`` and ``v = x/(lambda - p)``.

    A real pole: ``v``, or ``x + (p - z) v`` with a zero.  A conjugate pair on a real signal:
    ``(x) + 2 Re(r v)`` with the pair's residue ``r = prod(p - z) / (p - conj p)`` (``x`` with two zeros).

    Parameters
    ----------
    poles, zeros : list of complex
        The group.
    x, v : ndarray or complex
        The group's input and its first pole's section output (samples or one sample).
    """
    if len(poles) == 2:
        p, pc = poles
        r = (np.prod([p - z for z in zeros]) if zeros else 1.0) / (p - pc)
        return (x if len(zeros) == 2 else 0.0) + 2.0 * np.real(r * v)
    return v if not zeros else x + (poles[0] - zeros[0]) * v


def _check_leading(A, dt, scheme):
    if A[0] == 0.0 or not np.isfinite(A[0]) or abs(A[0]) < 1e-14 * np.abs(A[: min(A.size, 64)]).max():
        what = "GL coefficient sum_k a_k dt^-alpha_k" if scheme == "gl" else "coefficient"
        raise ParameterError(f"dt = {dt:g} makes the leading {what} of den (or of one of its first-order "
                             "sections) vanish; choose another dt")

