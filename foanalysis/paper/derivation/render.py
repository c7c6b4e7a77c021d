"""The derivation as one plain dict (``foanalysis derive --json``) and as markdown (``--markdown``).

The markdown uses only LaTeX that matplotlib's mathtext and GitHub markdown both render:
inline ``$...$`` formulas, no ``\\begin{matrix}``; the Routh table is a markdown table of ``$...$`` cells.
"""
import copy
import functools

import sympy as sp

from .chain import DERIVED_ROWS, chain_steps, printed_eq17, printed_eq18
from .model import DEFAULTS, K_E_VALUES, PAPER_SIGMA_RANGE, SYM
from .prelim import prelim_steps
from .variants import sigma_bounds
from ...analysis.routh import routh_table

__all__ = ["derivation_result", "derivation_markdown", "derivation_steps"]

CONVENTIONS = {
    "force_error": "e_f = f_e - f_d (measured minus desired) in eq. 10",
    "environment": "f_e = -k_e e (elastic, ideal position tracking), eq. 13",
    "c_and_r": "c = f_d - f_e, r = f_d - hat f_e (eq. 15), hence e_f = -c",
    "feedback": "with these, eq. 11 as printed is a negative feedback (sigma term has the sign of k_e in eq. 16)",
    "delay_sum": "S(s) = sum_{n>=1} e^{-nTs} = 1/(e^{Ts} - 1); paper: S ~ (1 - Ts)/(Ts)",
    "branch": "(j w)^alpha = w^alpha e^{j alpha pi/2} for w > 0 (eq. 8)",
}
ASSUMPTIONS = [
    "position-based impedance, ideal position tracking (Sec. 3.3)",
    "eq. 10 read with the estimated position ê = e + delta p_e (as eq. 12 uses it)",
    "elastic environment f_e = -k_e e with constant k_e over the analysis",
    "adaptive law eq. 11 at sample period T, rho(0) = 0",
    "S = sum_{n>=1} e^{-nTs} ~ (1 - Ts)/(Ts) (the paper's approximation) for the main bound",
]


@functools.lru_cache(maxsize=1)
def derivation_steps():
    """All steps, eq. 1-20, in order (cached: the sympy work is done once per process)."""
    return tuple(prelim_steps() + chain_steps())


@functools.lru_cache(maxsize=1)
def _result():
    steps = derivation_steps()
    bounds = sigma_bounds()
    printed_table = routh_table(printed_eq17(), SYM["s"])
    errata = []
    for st in steps:
        if st.erratum:
            errata.append({"equation": st.equation, **st.erratum})
    by_k = {f"{kv:g}": {"printed_eq20": bounds.printed_eq20["values_by_k_e"][f"{kv:g}"],
                        "derived": bounds.derived["values_by_k_e"][f"{kv:g}"],
                        **{v["name"]: v["values_by_k_e"][f"{kv:g}"] for v in bounds.variants}}
            for kv in K_E_VALUES}
    return {
        "paper": "Fractional-order impedance control (000_c60a2572628b53f4), eq. 1-20",
        "conventions": CONVENTIONS,
        "assumptions": ASSUMPTIONS,
        "parameters": {**DEFAULTS, "k_e_values": list(K_E_VALUES)},
        "paper_sigma_range": list(PAPER_SIGMA_RANGE),
        "steps": [st.as_dict() for st in steps],
        "routh_rows": ["s^3", "s^2", "s^1", "s^0"],
        "routh_table": [[sp.sstr(c) for c in row] for row in DERIVED_ROWS],
        "routh_table_printed_eq17": printed_table.as_dict()["table"],
        "sigma_bound": {"printed_eq20": bounds.printed_eq20, "derived": bounds.derived},
        "variants": list(bounds.variants),
        "values_by_k_e": by_k,
        "errata": errata,
    }


def derivation_result():
    """The whole derivation at the Sec. 4.1 parameters, as the dict ``foanalysis derive --json`` prints.

    Returns
    -------
    dict
        ``steps`` (one per printed equation 1-20: ``equation``, ``printed``, ``derived``,
        ``agrees``, ``note``), ``routh_table`` (corrected eq. 18, rows s^3..s^0),
        ``sigma_bound`` (``printed_eq20`` and ``derived``, each ``formula`` + ``value``), ``variants``,
        ``values_by_k_e`` (k_e = 7200, 8000, 8800) and ``errata``.  A fresh copy on every call.

    Examples
    --------
    >>> r = derivation_result()
    >>> round(r["sigma_bound"]["derived"]["value"], 4), round(r["sigma_bound"]["printed_eq20"]["value"], 4)
    (0.2009, 0.0422)
    """
    return copy.deepcopy(_result())


def _tex(obj):
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (list, tuple)):
        return r",\ ".join(_tex(o) for o in obj)
    return sp.latex(obj)


def _md_escape(text):
    return text.replace("|", "\\|")


def derivation_markdown():
    """Markdown text of ``foanalysis derive --markdown`` (mathtext- and GitHub-compatible LaTeX)."""
    res = _result()
    lines = ["# Derivation of the stability analysis (eq. 1-20)", "",
             "Sign convention: " + "; ".join(CONVENTIONS.values()) + ".", "",
             "Assumptions: " + "; ".join(ASSUMPTIONS) + ".", ""]
    for st in derivation_steps():
        lines.append(f"## Eq. {st.equation}: {st.title} ({st.kind}) - {'agrees' if st.agrees else 'DIFFERS'}")
        lines.append("")
        if isinstance(st.printed, (list, tuple)) and st.printed and isinstance(st.printed[0], list):
            lines.append("Printed: see the Routh tables below.")
        else:
            lines.append(f"Printed: ${_tex(st.printed)}$")
            lines.append("")
            if st.agrees and not isinstance(st.derived, str) and len(sp.sstr(st.derived)) > 300:
                lines.append("Derived: identical (exact sympy check, printed - derived = 0).")
            else:
                lines.append(f"Derived: ${_tex(st.derived)}$" if not isinstance(st.derived, str)
                             else f"Derived: {st.derived}")
        lines.append("")
        lines.append(_md_escape(st.note))
        lines.append("")
    lines += ["## Routh table of the corrected eq. 17", "", "| row | first | second |", "|---|---|---|"]
    for label, row in zip(("s^{3}", "s^{2}", "s^{1}", "s^{0}"), DERIVED_ROWS):
        lines.append(f"| ${label}$ | ${sp.latex(row[0])}$ | ${sp.latex(row[1])}$ |")
    lines += ["", "## Routh table of the printed eq. 17 (= printed eq. 18)", "", "| row | first | second |",
              "|---|---|---|"]
    # printed_eq18() is the print; the eq. 18 step checks it equals routh_table(printed eq. 17)
    for label, row in zip(("s^{3}", "s^{2}", "s^{1}", "s^{0}"), printed_eq18()):
        lines.append(f"| ${label}$ | ${sp.latex(row[0])}$ | ${sp.latex(row[1])}$ |")
    lines += ["", "## Bounds on sigma (Sec. 4.1: m_d = 1, b_d = 44, beta = 0.3, T = 0.004)", "",
              "| case | formula | k_e = 7200 | k_e = 8000 | k_e = 8800 | 0..0.05 inside |", "|---|---|---|---|---|---|"]
    sb = res["sigma_bound"]
    rows = [("printed eq. 20", sb["printed_eq20"]), ("derived", sb["derived"])]
    rows += [(v["name"], v) for v in res["variants"]]
    for name, b in rows:
        f = b["formula"]
        try:
            f = "$" + sp.latex(sp.sympify(f, locals={k: v for k, v in SYM.items()})) + "$"
        except (sp.SympifyError, SyntaxError, TypeError):
            pass
        vals = " | ".join(f"{b['values_by_k_e'][f'{kv:g}']:.6g}" for kv in K_E_VALUES)
        lines.append(f"| {name} | {f} | {vals} | {'yes' if b['paper_range_inside'] else 'no'} |")
    lines += ["", "## Errata", ""]
    for e in res["errata"]:
        own = "" if e.get("own_error", True) else " (inherited)"
        lines.append(f"- **Eq. {e['equation']}**{own}: printed `{e['printed']}`; correct `{e['correct']}`. "
                     f"Evidence: {_md_escape(e['evidence'])}")
    lines.append("")
    return "\n".join(lines)
