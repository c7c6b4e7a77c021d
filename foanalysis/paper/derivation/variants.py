"""The sigma bound both ways (printed eq. 20, derived) and under the other choices the paper leaves open.

Every polynomial case is settled by the Routh routine of :mod:`foanalysis.analysis.routh` on the
characteristic polynomial built by :func:`~foanalysis.paper.derivation.chain.characteristic`; the
closed forms of :mod:`foanalysis.paper.bounds` are checked against these formulas in the tests.
"""
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ...errors import require
from ...results import DictAccess
from ...analysis.routh import routh_table
from .chain import (
    DERIVED_BOUND,
    S_LAURENT,
    S_PAPER,
    characteristic,
    printed_eq17,
    printed_eq19,
    printed_eq20,
    upper_bound,
)
from .model import DEFAULTS, K_E_VALUES, PAPER_SIGMA_RANGE, SYM, is_zero

__all__ = ["DerivedBounds", "sigma_bounds", "bound_entry", "grid_boundary"]

m_d, b_d, k_e, T, sigma, beta, s = (SYM[k] for k in ("m_d", "b_d", "k_e", "T", "sigma", "beta", "s"))


def _value(expr, k_e_value):
    vals = {SYM[n]: v for n, v in DEFAULTS.items()}
    vals[k_e] = k_e_value
    return float(expr.subs(vals))


def grid_boundary(poly, k_e_values=K_E_VALUES, sigma_max=1.0, n=20001):
    """First sigma of a uniform grid on (0, sigma_max] that fails Routh, for each k_e.

    Evaluates the lambdified first-column conditions of ``poly`` (in ``s``) at the Sec. 4.1 values
    over the whole (k_e, sigma) grid at once; ``nan`` where no grid point fails.  This is an
    independent numeric check of each closed-form bound (grid step ``sigma_max/(n-1)``).

    Parameters
    ----------
    poly : sympy expression
        The characteristic polynomial in ``s``, symbolic in ``sigma, beta, T, m_d, b_d, k_e`` (the
        Sec. 4.1 values of ``beta, T, m_d, b_d`` are put in here).
    k_e_values : sequence of float
        Stiffnesses, N/m.
    sigma_max : float
        Upper end of the sigma grid.
    n : int
        Grid points on ``[0, sigma_max]``.
    """
    res = routh_table(poly, s)
    f = res.evaluator([sigma, beta, T, m_d, b_d, k_e])
    grid = np.linspace(0.0, sigma_max, n)[1:]
    kes = np.asarray(k_e_values, dtype=float)[:, None]
    stable, _ = f(grid[None, :], DEFAULTS["beta"], DEFAULTS["T"], DEFAULTS["m_d"], DEFAULTS["b_d"], kes)
    first_bad = np.argmax(~stable, axis=1)
    return [float(grid[i]) if not stable[row, i] else float("nan") for row, i in enumerate(first_bad)]


def bound_entry(formula, text, poly=None, note=""):
    """Dict with formula, value at defaults, values for k_e in K_E_VALUES and the 0..0.05 check.

    Parameters
    ----------
    formula : sympy expression or None
        The bound (None: no bound exists).
    text : str
        The formula as text for the report.
    poly : sympy expression, optional
        The characteristic polynomial the bound comes from (for the grid check).
    note : str
        Remark shown beside the bound.
    """
    by_k = {f"{kv:g}": _value(formula, kv) for kv in K_E_VALUES} if formula is not None else \
        {f"{kv:g}": 0.0 for kv in K_E_VALUES}
    value = by_k[f"{DEFAULTS['k_e']:g}"]
    d = {"formula": text, "value": value, "values_by_k_e": by_k,
         "paper_range_inside": bool(all(v > PAPER_SIGMA_RANGE[1] for v in by_k.values()))}
    if poly is not None:
        d["characteristic"] = sp.sstr(sp.collect(sp.expand(poly), s, sp.factor)) + " = 0"
        d["grid_check_by_k_e"] = (dict(zip(by_k, grid_boundary(poly))) if formula is not None else None)
    if note:
        d["note"] = note
    return d


def _poly_bound(poly):
    (b,) = upper_bound(routh_table(poly, s).first_column[2:3])
    return b


@dataclass(frozen=True)
class DerivedBounds(DictAccess):
    """The symbolic sigma bounds of the derivation (see :func:`sigma_bounds`).

    Not :class:`foanalysis.paper.regions.SigmaBounds` (numbers of the exact sampled loop at one parameter
    set): these are formulas with their values at the Sec. 4.1 stiffnesses.  Dict-style access
    (``bounds["derived"]``) still works, with a DeprecationWarning.

    Attributes
    ----------
    printed_eq20, derived : dict
        Eq. 20 as printed and the corrected bound, each as :func:`bound_entry` builds it
        (``formula``, ``value``, ``values_by_k_e``, ``paper_range_inside``, ...).
    variants : tuple of dict
        The variants (other gains, S approximations and sign conventions), each a bound entry
        with ``name`` and ``description``.
    """

    printed_eq20: dict
    derived: dict
    variants: tuple

    def as_dict(self):
        """``{"printed_eq20": {...}, "derived": {...}, "variants": [...]}`` (the derivation's JSON)."""
        return {"printed_eq20": self.printed_eq20, "derived": self.derived, "variants": list(self.variants)}


def sigma_bounds():
    """The printed and derived bounds, and the variants (formulas + numbers).

    Paper: eq. 16, eq. 17, eq. 20

    Returns
    -------
    DerivedBounds
        ``printed_eq20``, ``derived`` and ``variants``; each bound has ``formula``, ``value``
        (Sec. 4.1, k_e = 8000), ``values_by_k_e`` (7200, 8000, 8800) and ``paper_range_inside``
        (is 0..0.05 inside the bound for every k_e).
    """
    p17 = printed_eq17()
    printed = bound_entry(printed_eq20(), "b_d*T*beta*(1 - beta)/((1 - beta)*m_d + b_d*T)", p17,
                          "eq. 20 as printed; the exact Routh bound of the printed eq. 17")
    d17 = characteristic(S_PAPER)
    require(is_zero(sp.together(_poly_bound(d17) - DERIVED_BOUND)), "the Routh bound of the corrected eq. 17 is "
            "DERIVED_BOUND")
    derived = bound_entry(DERIVED_BOUND, "b_d*T/((1 - beta)*m_d + b_d*T)", d17,
                          "S ~ (1 - Ts)/(Ts) as in the paper, eq. 11 as printed, e_f = f_e - f_d (negative feedback)")
    variants = []

    p7 = characteristic(S_PAPER, gain=sigma)
    b7 = _poly_bound(p7)
    require(is_zero(sp.together(b7 - printed_eq20())) and is_zero(p7 - p17), "eq. 7's gain reproduces the printed "
            "eq. 17 and eq. 20")
    variants.append(dict(name="eq7_gain", description="increment sigma c / b_d per sample (eq. 7's gain, no "
                         "beta(1-beta)); reproduces the printed eq. 17 and eq. 20 exactly",
                         **bound_entry(b7, "b_d*T*beta*(1 - beta)/((1 - beta)*m_d + b_d*T)", p7)))
    pl = characteristic(S_LAURENT)
    bl = _poly_bound(pl)
    require(is_zero(sp.together(bl - b_d * T / ((1 - beta) * m_d + b_d * T / 2))), "the Laurent-S bound is "
            "b_d T / ((1 - beta) m_d + b_d T / 2)")
    variants.append(dict(name="laurent_S", description="S ~ 1/(Ts) - 1/2, the correct first two terms of the "
                         "Laurent series of 1/(e^(Ts) - 1) (the paper's (1-Ts)/(Ts) has constant term -1)",
                         **bound_entry(bl, "b_d*T/((1 - beta)*m_d + b_d*T/2)", pl)))
    pc = characteristic(1 / (T * s))
    bc = _poly_bound(pc)
    require(is_zero(sp.together(bc - b_d * T / ((1 - beta) * m_d))), "the continuous-integral bound is "
            "b_d T / ((1 - beta) m_d)")
    variants.append(dict(name="continuous_integral", description="continuous-time integral law "
                         "rho' = sigma beta(1-beta) c / (b_d T), i.e. S -> 1/(Ts)",
                         **bound_entry(bc, "b_d*T/((1 - beta)*m_d)", pc)))
    variants.append(dict(name="exact_S", description="exact S = 1/(e^(Ts) - 1): quasi-polynomial "
                         "((1-beta) m_d s^2 + b_d s + beta(1-beta) k_e)(e^(Ts) - 1) + sigma beta(1-beta) k_e = 0",
                         **bound_entry(None, "none: unstable for every sigma > 0", None, _exact_s_note())))
    pp = characteristic(S_PAPER, sign=-1)
    a0 = sp.factor(pp.coeff(s, 0))
    variants.append(dict(name="positive_feedback", description="other sign convention: c := f_e - f_d in eq. 11 "
                         "(the law then reinforces the force error)",
                         **bound_entry(None, "none: unstable for every sigma > 0", None,
                                       f"constant coefficient {sp.sstr(a0)} < 0 for sigma > 0, so a real positive root "
                                       "exists (also with the exact S, since S(0+) = +inf)")))
    cond1 = printed_eq19()[0]
    (b19,) = upper_bound([cond1])
    variants.append(dict(name="eq19_as_printed", description="eq. 19's first condition taken literally (k_e "
                         "misplaced); depends on k_e and is dimensionally inconsistent",
                         **bound_entry(b19, "b_d*T*beta*(1 - beta)/((1 - beta)*m_d*k_e + b_d*T)")))
    return DerivedBounds(printed, derived, tuple(variants))


def _exact_s_note():
    import mpmath as mp

    from ..bounds import exact_s_root_shift

    bt, Tv, md, bd, ke = (DEFAULTS[k] for k in ("beta", "T", "m_d", "b_d", "k_e"))
    K = bt * (1 - bt) * ke
    sig = 0.01
    f = lambda z: ((1 - bt) * md * z ** 2 + bd * z + K) * (mp.exp(Tv * z) - 1) + sig * K
    root = mp.findroot(f, 2j * mp.pi / Tv + 1e-3)
    first = float(exact_s_root_shift(sig, bt, Tv, md, bd, ke))
    return (f"at sigma = 0 the roots s_k = 2 pi j k / T lie on the imaginary axis; for sigma > 0 they move right by "
            f"Re delta_k = sigma K ((1-beta) m_d w_k^2 - K)/(T |P(j w_k)|^2) > 0 (K = beta(1-beta) k_e) whenever "
            f"w_k^2 > beta k_e / m_d. At Sec. 4.1 values and sigma = 0.01: first order {first:.6g}, mpmath root "
            f"{complex(root).real:.6g} + {complex(root).imag:.6g}j. A neutral-type artefact of writing the sampled "
            "update as a continuous-time delay-difference equation; a sampled-data (ZOH) model is needed for an exact "
            "verdict.")
