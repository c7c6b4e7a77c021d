"""Symbols, sign conventions and helpers shared by the derivation steps (eq. 1-20).

Sign convention (the one that makes the printed adaptive law eq. 11 a negative feedback):

* ``e_f = f_e - f_d`` in eq. 10 (measured minus desired force);
* the environment is elastic, ``f_e = -k_e e`` (eq. 13), under ideal position tracking;
* ``c = f_d - f_e`` and ``r = f_d - hat f_e`` (eq. 15), so ``e_f = -c``;
* ``S(s) = sum_{n>=1} e^{-nTs}`` is the Laplace image of the accumulated compensation (eq. 16).

Every symbol except ``s`` and ``t`` is positive; ``beta`` is in (0, 1) (Sec. 3.2).
"""
from dataclasses import dataclass, field

import sympy as sp

from ..claims import SIGMA_RANGE as PAPER_SIGMA_RANGE  # noqa: F401  (Sec. 4.1; re-exported for the steps)
from ..params import PAPER_DEFAULT, PAPER_SCENARIO

__all__ = ["SYM", "Step", "DEFAULTS", "K_E_VALUES", "same_equation", "is_zero", "laplace_image", "delay_sum"]

_p = dict(positive=True)
SYM = {
    "m_d": sp.Symbol("m_d", **_p),
    "b_d": sp.Symbol("b_d", **_p),
    "k_d": sp.Symbol("k_d", **_p),
    "k_e": sp.Symbol("k_e", **_p),
    "T": sp.Symbol("T", **_p),
    "sigma": sp.Symbol("sigma", **_p),
    "beta": sp.Symbol("beta", **_p),
    "alpha": sp.Symbol("alpha", **_p),
    "omega": sp.Symbol("omega", **_p),
    "rho": sp.Symbol("rho"),
    "h": sp.Symbol("h", **_p),
    "s": sp.Symbol("s"),
    "t": sp.Symbol("t", real=True),
    "S": sp.Symbol("S"),  # stands for sum_{n>=1} e^{-nTs}
}

# Sec. 4.1 values used for the numbers, read from the parameter sets (k_e: the mean of
# k_e + k_e_amplitude sin(pi t / 2)); "T" is the derivation's symbol of the sample period dt.
DEFAULTS = {"m_d": PAPER_DEFAULT.m_d, "b_d": PAPER_DEFAULT.b_d, "beta": PAPER_DEFAULT.beta, "T": PAPER_SCENARIO.dt,
            "k_e": PAPER_SCENARIO.k_e}
# The stiffness range of Sec. 4.1: min, mean and max of k_e + k_e_amplitude sin(pi t / 2).
K_E_VALUES = (PAPER_SCENARIO.k_e - PAPER_SCENARIO.k_e_amplitude, PAPER_SCENARIO.k_e,
              PAPER_SCENARIO.k_e + PAPER_SCENARIO.k_e_amplitude)


@dataclass
class Step:
    """One printed equation next to our own derivation of it.

    Attributes
    ----------
    equation : str
        Bare equation number, e.g. ``"17"``.
    title : str
        What the step does.
    printed : sympy object
        The equation as printed, entered verbatim (an expression means ``expr = 0`` or the
        right-hand side, as the note says).
    derived : sympy object
        Our derivation of the same quantity.
    agrees : bool
        Whether printed and derived are the same (exact sympy check).
    note : str
        How it was checked; if it differs, by how much and why.
    kind : str
        ``"derivation"``, ``"definition"`` (a model choice, checked for consistency only) or
        ``"approximation"``.
    difference : sympy object or None
        ``printed - derived`` (or the relevant discrepancy) when they differ.
    erratum : dict or None
        ``{"printed", "correct", "evidence"}`` when the print is wrong.
    """

    equation: str
    title: str
    printed: object
    derived: object
    agrees: bool
    note: str
    kind: str = "derivation"
    difference: object = None
    erratum: dict = field(default=None)

    def as_dict(self):
        d = {
            "equation": self.equation,
            "title": self.title,
            "kind": self.kind,
            "printed": _text(self.printed),
            "derived": _text(self.derived),
            "agrees": bool(self.agrees),
            "note": self.note,
        }
        if self.difference is not None:
            d["difference"] = _text(self.difference)
        return d


def _text(obj):
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (list, tuple)):
        # a table (list of rows) keeps its rows visible: "[a, b]; [c, d]"
        return "; ".join("[" + ", ".join(_text(x) for x in o) + "]" if isinstance(o, (list, tuple)) else _text(o)
                         for o in obj)
    return sp.sstr(obj)


def is_zero(expr):
    """Exact zero test of a rational (or exp/ff-expanded) expression, without simplify.

    Parameters
    ----------
    expr : sympy expression
        The expression tested.
    """
    return sp.cancel(sp.expand(expr)) == 0


def same_equation(a, b, *variables):
    """True if ``a = 0`` and ``b = 0`` are the same equation: ``a/b`` free of ``variables``.

    Parameters
    ----------
    a, b : sympy.Eq or expression
        The left-hand sides of ``a = 0`` and ``b = 0``.
    *variables : sympy.Symbol
        The unknowns: ``a`` and ``b`` may differ by a non-zero factor that is free of them.
    """
    ratio = sp.cancel(sp.together(a / b))
    return ratio != 0 and not (ratio.free_symbols & set(variables))


def delay_sum(fn, t, T, start, stop):
    """``fn(t - start T) + ... + fn(t - stop T)`` written out (finite, since rho(0) = 0).

    Parameters
    ----------
    fn : sympy.Function
        The delayed function ``c``.
    t, T : sympy.Symbol
        Time and sample period.
    start, stop : int
        First and last delay index ``n`` of ``sum_n fn(t - n T)``.
    """
    return sp.Add(*[fn(t - n * T) for n in range(start, stop + 1)])


def laplace_image(expr, funcs, t, s, T):
    """Laplace image of a linear delay-differential expression with zero initial conditions.

    ``funcs`` maps an undefined function (``c``) to the symbol of its image (``C``):
    ``d^k c/dt^k -> s^k C`` and ``c(t - nT) -> e^{-nTs} C``.  The mapping is the
    differentiation and shift theorems, applied term by term.

    Parameters
    ----------
    expr : sympy expression
        A linear expression in the functions of ``funcs``, their derivatives and delayed copies.
    funcs : dict
        ``{function: its Laplace image symbol}``.
    t, s : sympy.Symbol
        Time and Laplace variable.
    T : sympy.Symbol
        The sample period of the delays ``t - n T``; not used (each shift is read from its
        argument), kept for callers.
    """
    reps = {}
    for d in expr.atoms(sp.Derivative):
        f = d.expr.func
        if f in funcs:
            reps[d] = s ** d.derivative_count * funcs[f]
    expr = expr.xreplace(reps)
    reps = {}
    for a in expr.atoms(sp.core.function.AppliedUndef):
        if a.func in funcs:
            shift = sp.expand(t - a.args[0])  # = n T
            reps[a] = sp.exp(-shift * s) * funcs[a.func]
    return sp.expand(expr.xreplace(reps))
