"""Poles, zeros and stability of FO systems, delays in the loop included.

* Delay-free denominators: :func:`foanalysis.systems.stability.fo_stability` (Matignon's theorem with the
  exact commensurate order, checked by the argument principle).
* Denominators with delays (a loop closed around ``exp(-L s)``): the argument principle on the
  quasi-polynomial ``D(j w) = sum c_k (j w)^{a_k} exp(-j w L_k)`` along the imaginary axis.  It
  holds for *retarded* quasi-polynomials, whose highest-order term is delay-free and alone at its
  order: then on a large right half-circle that term dominates (``|exp(-L s)| <= 1`` there) and the
  number of zeros in ``Re s >= 0`` is ``Z = a_top/2 - (phi(inf) - phi(0))/pi`` as for
  pseudo-polynomials.  Neutral or advanced ones (a delayed term of top order) can have infinitely
  many zeros near the axis: refused with a clear error, never a guessed verdict.
"""
import math
from dataclasses import dataclass, field

from ..errors import ParameterError

__all__ = ["SystemStability", "system_stability", "system_roots", "delay_argument_principle"]

_MAX_POINTS = 2_000_000  # grid points of the delay argument principle (bounded memory)


@dataclass
class SystemStability:
    """Verdict on the denominator of an FO system.

    Attributes
    ----------
    stable : bool
        No zero of ``D`` in ``|arg s| <= pi/2`` (BIBO stable, common factors not cancelled).
    method : str
        "matignon", "argument-principle" or "argument-principle (delays)".
    n_unstable : int or None
        Zeros in ``Re s >= 0`` (None when a zero sits on the imaginary axis).
    details : dict
        The evidence of the method(s).
    """

    stable: bool
    method: str
    n_unstable: object
    details: dict = field(default_factory=dict)

    def as_dict(self):
        return {"stable": bool(self.stable), "method": self.method, "n_unstable": self.n_unstable,
                "details": self.details}


def system_stability(g):
    """Stability of the denominator of an :class:`~foanalysis.systems.FOTF` (see module doc).

    Parameters
    ----------
    g : FOTF
        The system.
    """
    if not g.den.has_delay:
        from .stability import fo_stability

        den = g.den.to_fopoly()
        if den.degree == 0:
            return SystemStability(True, "constant denominator", 0, {"note": "no poles"})
        # Matignon up to degree 300 in w = s^q (companion eigenvalues); beyond, the argument
        # principle alone decides (exact as well, and its cost does not grow with the degree)
        r = fo_stability(den, max_degree=300)
        n = r.matignon.n_unstable if r.method == "matignon" else r.argument_principle.n_unstable
        return SystemStability(bool(r.stable), r.method, n, r.as_dict())
    ap = delay_argument_principle(g.den)
    return SystemStability(bool(ap.stable), "argument-principle (delays)", ap.n_unstable, ap.as_dict())


def system_roots(poly, which, g, max_degree=2000):
    """Roots of a delay-free numerator/denominator on the principal sheet, by decreasing real part.

    A zero at the branch point ``s = 0`` is listed ``a0`` times for an integer lowest order ``a0``
    and once for a fractional one.

    Parameters
    ----------
    poly : QuasiPoly
        The delay-free numerator or denominator.
    which : {"num", "den"}
        Which one it is (for the messages).
    g : FOTF
        The system (for the messages).
    max_degree : int
        Largest degree in ``w = s^q`` attempted.
    """
    import numpy as np

    from .stability import matignon_test

    if poly.has_delay:
        raise ParameterError(f"{'poles' if which == 'den' else 'zeros'} of {g} are not supported: the "
                             f"{which} carries delays (a quasi-polynomial has infinitely many roots)")
    if poly.is_zero or poly.degree == 0:
        return np.zeros(0, dtype=complex)
    p = poly.to_fopoly()
    mat = matignon_test(p, max_degree=max_degree)
    if not mat.applicable:
        raise ParameterError(f"roots of {which} = {p} need degree {mat.degree_w} in w = s^q "
                             f"(q = {mat.base_order}); the limit is {max_degree}")
    roots = np.array([complex(r, i) for r, i in mat.roots_s], dtype=complex)
    a0 = p.orders[-1]
    if a0 > 0:
        k = int(a0) if a0.denominator == 1 else 1
        roots = np.concatenate((roots, np.zeros(k, dtype=complex)))
    return roots[np.lexsort((-roots.imag, -roots.real))]


def delay_argument_principle(den, tol=math.pi / 4, max_rounds=60):
    """Count the zeros of a retarded quasi-polynomial in ``Re s >= 0`` (module docstring).

    Parameters
    ----------
    den : QuasiPoly
        The denominator (retarded: its highest order has no delay).
    tol : float
        Largest phase step (rad) between grid points before the grid is refined.
    max_rounds : int
        Refinement rounds at most.

    Returns
    -------
    ArgumentPrincipleResult
        As :func:`foanalysis.systems.stability.argument_principle_test` (``stable``, ``n_unstable``: None
        if a zero is on the axis, ``zero_at_origin``, ``on_axis``, ``winding_count``,
        ``omega_range`` in log10 rad/s, ``n_points``); indexing it like the dict returned before
        still works (DeprecationWarning).

    Raises
    ------
    ParameterError
        For a neutral or advanced quasi-polynomial, or one whose axis needs more than
        2 000 000 grid points.
    """

    from .stability import ArgumentPrincipleResult, argument_principle_count

    amin = min(den.orders)
    top = den.terms[0]
    if len([t for t in den.terms if t[0] == top[0]]) > 1 or top[1] != 0:
        raise ParameterError(
            f"stability of the denominator {den} is not supported: its highest-order term is delayed or "
            "shares its order with a delayed term (a neutral/advanced quasi-polynomial)")
    orders = [float(a - amin) for a in den.orders]
    delays = [float(L) for L in den.delays]
    coefs = list(den.coefficients)
    c0 = sum(c for a, c in zip(orders, coefs) if a == 0.0)
    if c0 == 0.0:  # the lowest-order terms cancel at s = 0: a zero at the origin, on the boundary
        return ArgumentPrincipleResult(stable=False, n_unstable=None, zero_at_origin=bool(amin > 0), on_axis=True,
                                       winding_count=None, omega_range=None, n_points=0)
    k = len(coefs)
    a_top, c_top = orders[0], coefs[0]
    # below lo the constant group is within a factor 4 of c0 and dominates 4:1, and the delays have
    # turned by less than 0.05 rad; above hi the top term dominates
    lmax = max(delays)
    los = [(math.log(0.25 / k) + math.log(abs(c0)) - math.log(abs(c))) / a
           for a, c in zip(orders, coefs) if a > 0]
    if lmax > 0:
        los.append(math.log(0.05 / lmax))
    his = [(math.log(4 * k) + math.log(abs(c)) - math.log(abs(c_top))) / (a_top - a)
           for a, c in zip(orders[1:], coefs[1:])]
    log_lo, log_hi = min(los) - 1.0, max(max(his), min(los)) + 1.0
    decades = (log_hi - log_lo) / math.log(10)
    # a delay turns the phase by L w: start with 16 points per turn at the top frequency
    n0 = int(200 * decades + 16 * lmax * math.exp(log_hi) / (2 * math.pi)) + 2
    if n0 > _MAX_POINTS:
        raise ParameterError(f"stability of {den}: the axis needs about {n0} points (limit {_MAX_POINTS}); "
                             "the delays are long against the frequencies where the terms balance")
    return argument_principle_count(orders, coefs, log_lo, log_hi, amin > 0, str(den), delays=delays, start=n0)
