"""Report section: the derivation of eq. 10-20, printed beside derived, the Routh table, the errata."""
import re

from ..errors import require
from .section import Section

TITLE = "Derivation of the stability analysis (eq. 1-20) and errata"


def _demote(md):
    # The derivation's own headings sit below this section's "##".
    return re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 2) + " ", md, flags=re.M)


def _errata_table(errata):
    rows = ["| eq. | printed | correct | evidence |", "|---|---|---|---|"]
    for e in errata:
        cells = [e["equation"], e["printed"], e["correct"], e["evidence"]]
        rows.append("| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    return "\n".join(rows)


def build(ctx):
    """Build the derivation section of the report.

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper.derivation import derivation_markdown, derivation_result
    from ..paper.claims import TEXT_ERRATA, fmt, make_claim
    from ..paper.measures import laurent_S

    result = derivation_result()
    sb = result["sigma_bound"]
    lo, hi = result["paper_sigma_range"]
    agree = [s for s in result["steps"] if s["agrees"]]
    differ = [s for s in result["steps"] if not s["agrees"]]
    ser = laurent_S()
    # the constant term of S is computed here, not copied: check the stored erratum against it
    require(ser["exact"][1] == "-1/2" and ser["paper"][1] == "-1",
            f"the constant terms of S are -1/2 (exact) and -1 (paper), got {ser}")
    md = f"""
The chain eq. 1-20 is regenerated with sympy (`foanalysis derive`, scripts in `derivations/`): each printed equation
is entered verbatim, our own is derived from the stated assumptions, and the two are compared exactly.
{len(agree)} steps agree, {len(differ)} differ (eq. {', '.join(s['equation'] for s in differ)}).

**Sigma bound.** Printed eq. 20: `{sb['printed_eq20']['formula']}` = **{sb['printed_eq20']['value']:.4g}** at the
defaults; derived (the paper's own approximation, eq. 11 as printed, negative-feedback convention):
`{sb['derived']['formula']}` = **{sb['derived']['value']:.4g}** (both independent of k_e; values for
k_e = 7200, 8000, 8800 in `numbers.json`). The paper's range {lo:g}..{hi:g} is
{'inside' if sb['printed_eq20']['paper_range_inside'] else 'NOT inside'} its own printed bound and
{'inside' if sb['derived']['paper_range_inside'] else 'not inside'} the derived one.

**Errata found in the derivation chain** ({len(result['errata'])}; "inherited" marks a step that is correct given the
step before it and only carries that step's error):

{_errata_table([dict(e, equation=e["equation"] + ("" if e.get("own_error", True) else " (inherited)"))
                for e in result["errata"]])}

**Errata in the text around the equations** ({len(TEXT_ERRATA)}; the Laurent coefficients of S are computed with sympy:
{', '.join(ser['exact'])} for (Ts)^-1, (Ts)^0, (Ts)^1; the paper's approximation has {', '.join(ser['paper'])}):

{_errata_table(TEXT_ERRATA)}

<details><summary>The whole chain, step by step (printed, derived, verdict)</summary>

{_demote(derivation_markdown())}

</details>
"""
    claims = [
        make_claim("Eq. 20: 0 < sigma < b_d T beta(1-beta)/((1-beta) m_d + b_d T) follows from eq. 10-19",
                   fmt(sb["printed_eq20"]["value"], 4), f"derived {fmt(sb['derived']['value'], 4)}", "does not hold",
                   "Eq. 20 is the correct Routh consequence of the printed eq. 17, but eq. 17 itself does not follow from "
                   "eq. 11/15/16: the sigma term of the printed polynomial carries no beta(1-beta) (see errata).",
                   source="eq. 20", category="erratum"),
        make_claim("Sec. 4.1 range 0 <= sigma <= 0.05 lies inside the eq. 20 bound", f"{lo:g}..{hi:g}",
                   f"printed bound {fmt(sb['printed_eq20']['value'], 4)}",
                   "holds" if sb["printed_eq20"]["paper_range_inside"] else "does not hold",
                   "The paper's chosen sigma_max = 0.05 exceeds its own printed bound; it is inside the corrected bound "
                   f"{fmt(sb['derived']['value'], 4)}.", source="Sec. 4.1, eq. 20", category="erratum"),
    ]
    # Eq. 8 and eq. 10 are claims of the frequency section, eq. 20 is the claim above: not listed twice.
    for e in result["errata"]:
        if e["equation"] in ("8", "10", "20"):
            continue
        if e.get("own_error", True):
            claims.append(make_claim(f"Eq. {e['equation']} as printed", str(e["printed"])[:120],
                                     str(e["correct"])[:120], "does not hold", str(e["evidence"])[:300],
                                     source=f"eq. {e['equation']}", category="erratum"))
        else:  # correct given the printed step before it: the step holds, the error is that step's
            claims.append(make_claim(f"Eq. {e['equation']} follows from the equation before it as printed",
                                     str(e["printed"])[:120], "the same expression, from the printed step before",
                                     "holds", f"{str(e['evidence'])[:240]}. It inherits the error of the step before "
                                     "(no error of its own); against the corrected chain it differs only through it.",
                                     source=f"eq. {e['equation']}", category="erratum"))
    for e in TEXT_ERRATA:
        claims.append(make_claim(f"{e['equation'] if not e['equation'][0].isdigit() else 'Eq. ' + e['equation']}: "
                                 f"{e['printed']}", e["printed"], e["correct"], "does not hold", e["evidence"],
                                 source=e["equation"] if not e["equation"][0].isdigit() else f"eq. {e['equation']}",
                                 category="erratum"))
    numbers = {k: result[k] for k in ("conventions", "assumptions", "parameters", "paper_sigma_range", "sigma_bound",
                                       "variants", "values_by_k_e", "errata")}
    numbers["text_errata"] = TEXT_ERRATA
    numbers["laurent_S"] = ser
    numbers["steps"] = [{k: s[k] for k in ("equation", "agrees")} for s in result["steps"]]
    regenerate = [("foanalysis derive --markdown", "the derivation chain and Routh table"),
                  ("foanalysis derive --json", "the steps, bounds and errata as numbers")]
    return Section("derivation", TITLE, md, numbers, claims, regenerate)
