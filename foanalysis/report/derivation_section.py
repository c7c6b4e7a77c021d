"""Report section: the derivation of eq. 10-20, printed beside derived, the Routh table, the errata."""
import re

from .build import Section, claim

TITLE = "Derivation of the stability analysis (eq. 1-20) and errata"


def _demote(md):
    # The derivation's own headings sit below this section's "##".
    return re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 2) + " ", md, flags=re.M)


def build(ctx):
    from ..derivation import derivation_markdown, derivation_result

    result = derivation_result()
    sb = result["sigma_bound"]
    lo, hi = result["paper_sigma_range"]
    agree = [s for s in result["steps"] if s["agrees"]]
    differ = [s for s in result["steps"] if not s["agrees"]]
    errata_rows = ["| eq. | printed | correct | evidence |", "|---|---|---|---|"]
    for e in result["errata"]:
        cells = [e["equation"], e["printed"], e["correct"], e["evidence"]]
        errata_rows.append("| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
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

**Errata found** ({len(result['errata'])}):

{chr(10).join(errata_rows)}

<details><summary>The whole chain, step by step (printed, derived, verdict)</summary>

{_demote(derivation_markdown())}

</details>
"""
    claims = [
        claim("Eq. 20: 0 < sigma < b_d T beta(1-beta)/((1-beta) m_d + b_d T) follows from eq. 10-19",
              f"{sb['printed_eq20']['value']:.4g}", f"derived {sb['derived']['value']:.4g}", False,
              "Eq. 20 is the correct Routh consequence of the printed eq. 17, but eq. 17 itself does not follow from "
              "eq. 11/15/16: the sigma term of the printed polynomial carries no beta(1-beta) (see errata)."),
        claim("Sec. 4.1 range 0 <= sigma <= 0.05 lies inside the eq. 20 bound", f"{lo:g}..{hi:g}",
              f"printed bound {sb['printed_eq20']['value']:.4g}", bool(sb["printed_eq20"]["paper_range_inside"]),
              "The paper's chosen sigma_max = 0.05 exceeds its own printed bound; it is inside the corrected bound "
              f"{sb['derived']['value']:.4g}."),
    ]
    # Eq. 8 and eq. 10 are claims of the frequency section, eq. 20 is the claim above: not listed twice.
    for e in result["errata"]:
        if e["equation"] in ("8", "10", "20"):
            continue
        claims.append(claim(f"Eq. {e['equation']} as printed", str(e["printed"])[:120], str(e["correct"])[:120], False,
                            str(e["evidence"])[:300]))
    numbers = {k: result[k] for k in ("conventions", "assumptions", "parameters", "paper_sigma_range", "sigma_bound",
                                       "variants", "values_by_k_e", "errata")}
    numbers["steps"] = [{k: s[k] for k in ("equation", "agrees")} for s in result["steps"]]
    regenerate = [("foanalysis derive --markdown", "the derivation chain and Routh table"),
                  ("foanalysis derive --json", "the steps, bounds and errata as numbers")]
    return Section("derivation", TITLE, md, numbers, claims, regenerate)
