"""Report assembly: sections -> index.md + numbers.json + figures, written atomically."""
import json
import os
import shutil
import sys
import tempfile
import time

from .section import ReportContext, Section, build_section, progress_printer  # noqa: F401 (Section, build_section: their old place)
from .manifest import (
    MANIFEST,
    OLD_PREFIX,
    TMP_PREFIX,
    TMP_MARKER,
    check_destination,
    mark_temporary,
    remove_stale_temporaries,
    write_manifest,
)

__all__ = ["Section", "ReportContext", "build_report", "SECTIONS", "check_destination"]

# How the report cites the paper (a clone of the repository has no copy of it).
PAPER_TITLE = ("Enhancing Robotic Interaction: A Fractional-Order Impedance Control Strategy to Mitigate "
               "Overshooting and Improve Tracking in Dynamic Environments")
# The copy the analysis was made from prints no authors, venue, year or DOI; what it does print:
PAPER_REFERENCE = ("manuscript, 5 sections, 11 figures, 1 table, 20 references; keywords: force control, fractional "
                   "order, contact process, overshoot, impedance; authors, venue and year are not printed in the copy "
                   "analysed")

# Section modules, in the order they appear in index.md.
SECTIONS = ["frequency_section", "derivation_section", "stability_section", "simulation_section",
            "quadruped_section", "study_section", "unknowns_section"]


def apply_overrides(sections):
    """Put the verdicts over the space of unknowns (``numbers["overrides"]`` of a section, see
    :mod:`.unknowns_section`) into the claims they judge, in place and in their places.

    The single-setting verdict and measurement stay in the claim as ``default_setting_verdict`` and
    ``default_setting_ours``; the space verdict's table summary is ``space``.

    Parameters
    ----------
    sections : list of Section
        The built sections.

    Returns
    -------
    list of str
        Override keys that matched no claim (none in a complete report).
    """
    from ..paper.claims import HOLDS

    by_key = {c["key"]: c for s in sections for c in s.claims}
    missing = []
    for s in sections:
        for key, o in (s.numbers.get("overrides") or {}).items():
            c = by_key.get(key)
            if c is None:
                missing.append(key)
                continue
            c["judged_over_unknowns"] = bool(o.get("reached", True))
            if not c["judged_over_unknowns"]:  # --quick without the cached studies: marked, verdict kept
                c["reason"] = ("Quick mode: not judged over the unknowns (the full report does; this is the verdict "
                               "at the default setting). " + c["reason"])
                continue
            c["default_setting_verdict"], c["default_setting_ours"] = c["verdict"], c["ours"]
            c["verdict"], c["holds"], c["condition"] = o["verdict"], HOLDS[o["verdict"]], o["condition"]
            c["ours"] = f"{o['ours']}. At the default setting: {c['default_setting_ours']} ({c['default_setting_verdict']})"
            c["reason"] = f"{o['reason']} {c['reason']}"
            c["space"] = o.get("space")
    return missing


def claim(claim, paper, ours, holds, reason, **kw):
    """One row of the claims table (kept for callers of earlier versions).

    ``holds`` is a verdict of :data:`foanalysis.paper.claims.VERDICTS`, or True / False / None
    (None: "partly"); keyword arguments go to :func:`foanalysis.paper.claims.make_claim`.
    """
    from ..paper.claims import make_claim

    verdict = holds if isinstance(holds, str) else VERDICT[None if holds is None else bool(holds)]
    return make_claim(claim, paper, ours, verdict, reason, **kw)


VERDICT = {True: "holds", False: "does not hold", None: "partly"}


def _cell(x):
    return str(x).replace("|", "\\|").replace("\n", " ")


def _claims_table(claims, kind):
    rows = ["| # | claim | source | paper | ours | verdict | tolerance and reason |", "|---|---|---|---|---|---|---|"]
    for i, c in enumerate(claims, 1):
        if c.get("kind", "paper") != kind:
            continue
        verdict = f"**{c['verdict']}**" + (f": {c['condition']}" if c.get("condition") else "")
        if c.get("judged_over_unknowns") is False:
            verdict += " (quick: not judged over the unknowns)"
        if c.get("quick_unreached"):
            verdict += " (quick cannot reach this verdict; see the full report)"
        why = (f"{c['tolerance']}. " if c.get("tolerance") else "") + c["reason"]
        cells = [str(i), c["claim"], c.get("source", ""), c["paper"], c["ours"], verdict, why]
        rows.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(rows)


def _counts_line(claims):
    from ..paper.claims import count_by_category, count_verdicts

    counts = count_verdicts(claims)
    cats = count_by_category(claims)
    parts = []
    for kind, label in (("paper", "Claims of the paper"), ("toolkit", "Checks of the toolkit's own models")):
        n = sum(counts[kind].values())
        parts.append(f"**{label}: {n}; " + "; ".join(f"{v}: {k}" for v, k in counts[kind].items()) + ".**")
        if kind == "paper":  # printing errors apart from what the method does
            for cat, clabel in (("result", "substantive results (does the method do what the paper says)"),
                                ("erratum", "printing errors checked (typos, errata of equations)")):
                m = sum(cats[cat].values())
                parts.append(f"- of which {clabel}: {m}; " + "; ".join(f"{v}: {k}" for v, k in cats[cat].items()) + ".")
    return "\n\n".join(parts)


def _render(sections, quick):
    claims = [c for s in sections for c in s.claims]
    lines = [
        "# foanalysis report: fractional-order impedance control, claims checked",
        "",
        "The paper: *" + PAPER_TITLE + "* (" + PAPER_REFERENCE + "). "
        "Generated by `foanalysis report" + (" --quick" if quick else "") + "` from the paper's default scenario "
        "(Sec. 4.1: m_d = 1, b_d = 44, alpha = 1.3 (beta = 0.3), T = 4 ms, k_e = 8000 + 800 sin(pi t/2) N/m, "
        "F_d = 30 N, sigma in [0, 0.05]). Every number below is in `numbers.json`.",
        "",
        _counts_line(claims),
        "",
        "A verdict is *holds* (inside the stated tolerance), *does not hold*, *partly* (some parts or cases hold) or "
        "*inconclusive* (it flips with something the paper does not state; the condition says where it would hold). "
        "Tolerances follow from how precisely the paper states each number; they and the verdict functions live in "
        "`foanalysis.paper.claims`.",
        "",
        "## Contents",
        "",
    ]
    lines += [f"- [{s.title}](#{s.key})" for s in sections]
    lines += ["- [Claims table](#claims)", "- [How to regenerate](#regenerate)", ""]
    for s in sections:
        lines += [f'<a id="{s.key}"></a>', "", f"## {s.title}", "", s.markdown.strip(), ""]
    lines += ['<a id="claims"></a>', "", "## Claims table", "",
              "Each claim of the paper, our number beside it, the tolerance it is judged with and the verdict "
              "(# is the claim's position in the `claims` list of numbers.json).", "",
              _claims_table(claims, "paper"), "",
              "Checks of the toolkit's own models (not claims of the paper):", "",
              _claims_table(claims, "toolkit"), ""]
    lines += ['<a id="regenerate"></a>', "", "## How to regenerate", "",
              "The whole report: `foanalysis report` (`--quick` for coarse grids, `--out DIR` elsewhere). "
              "Each figure and table alone:", ""]
    for s in sections:
        for cmd, what in s.regenerate:
            lines.append(f"- {what}: `{cmd}`")
    if quick:
        lines += ["", "_Quick mode: coarser grids and shorter runs._", ""]
    return "\n".join(lines)


def build_report(out="reports", quick=False, progress=None, sections=None, jobs=None):
    """Build the report into ``out`` atomically.

    Parameters
    ----------
    out : str
        Destination folder (created or replaced only when the whole report is complete).
    quick : bool
        Coarser grids and shorter simulations; every section and figure is kept.
    progress : callable, optional
        Receives one-line progress messages (default: stderr with elapsed time).
    sections : list of str, optional
        Section module names (default :data:`SECTIONS`).
    jobs : int, optional
        Worker processes; sections are independent, so they run in parallel (default: up to 2,
        one per core, when ``progress`` is the default printer; 1 otherwise).  The output does
        not depend on it.

    Returns
    -------
    dict
        The content of ``numbers.json``.
    """
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "foanalysis"  # deterministic SVG ids

    if jobs is None:
        jobs = min(2, os.cpu_count() or 1) if progress is None else 1
    progress = progress or progress_printer(sys.stderr)
    out = os.path.abspath(out)
    parent = os.path.dirname(out)
    remove_stale_temporaries(parent, out)  # earlier killed runs; may put a renamed report back
    check_destination(out)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{os.getpid()}-", dir=parent)
    mark_temporary(tmp)
    os.chmod(tmp, 0o755)  # mkdtemp makes it private; a report is meant to be read
    t0 = time.monotonic()
    try:
        names = list(sections or SECTIONS)
        if jobs > 1 and len(names) > 1:
            from .workers import build_sections_in_workers

            built = build_sections_in_workers(names, tmp, quick, jobs)
        else:
            from .section_cache import cached_section

            ctx = ReportContext(folder=tmp, quick=quick, progress=progress)
            built = []
            for name in names:
                module = importlib.import_module(f"foanalysis.report.{name}")
                progress(f"section: {module.TITLE}")
                # the full report reads a section the same code built before (the quick one builds them all)
                built.append(module.build(ctx) if quick else cached_section(name, ctx, module.build))
        missing = apply_overrides(built)
        if quick:
            from ..paper.claims import QUICK_UNREACHED

            for c in (c for sec in built for c in sec.claims if c["key"] in QUICK_UNREACHED):
                c["quick_unreached"] = True
                c["reason"] = f"Quick mode cannot reach this verdict: {QUICK_UNREACHED[c['key']]}. {c['reason']}"
        if missing:
            progress(f"warning: verdicts over the unknowns for claims not in the report: {', '.join(missing)}")
        from ..paper.claims import count_by_category, count_verdicts

        claims = [c for s in built for c in s.claims]
        numbers = {
            "generator": "foanalysis report" + (" --quick" if quick else ""),
            "quick": quick,
            "sections": {s.key: s.numbers for s in built},
            "claims": claims,
            "counts": {"by_kind": count_verdicts(claims), "paper_by_category": count_by_category(claims)},
        }
        from ..jsonable import to_jsonable

        with open(os.path.join(tmp, "numbers.json"), "w") as fh:
            json.dump(to_jsonable(numbers), fh, indent=1, sort_keys=False, allow_nan=False)
            fh.write("\n")
        with open(os.path.join(tmp, "index.md"), "w") as fh:
            fh.write(_render(built, quick))
        os.remove(os.path.join(tmp, TMP_MARKER))
        write_manifest(tmp)
        mark_temporary(tmp)  # still ours until the swap (not in the manifest)
        # The destination may have changed during the build (minutes): check it again, at the last moment.
        check_destination(out)
        _swap_into_place(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    progress(f"wrote {out}/index.md in {time.monotonic() - t0:.0f} s")
    return numbers


# What a previous report folder may hold (kept for callers; the manifest now decides, see
# foanalysis.report.manifest).
REPORT_ENTRIES = {"index.md", "numbers.json", "figures", MANIFEST}


def _swap_into_place(tmp, out):
    """Replace ``out`` by ``tmp`` with two renames, so a reader never sees half a report.

    SIGINT/SIGTERM are held back between the renames (a signal there would leave ``out``
    missing); a SIGKILL there leaves the previous report as ``.report-old-<pid>-<name>``, which the
    next run puts back (:func:`~foanalysis.report.manifest.remove_stale_temporaries`).
    """
    import signal

    old = None
    blocked = {signal.SIGINT, signal.SIGTERM}
    try:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, blocked)
    except (AttributeError, ValueError, OSError):  # pragma: no cover - not POSIX / not main thread
        previous = None
    try:
        if os.path.exists(out):
            old = os.path.join(os.path.dirname(out), f"{OLD_PREFIX}{os.getpid()}-{os.path.basename(out)}")
            if os.path.lexists(old):
                if not os.path.isfile(os.path.join(old, TMP_MARKER)):  # not ours: never removed
                    from ..errors import ParameterError

                    raise ParameterError(f"out: {old!r} is in the way of the report's swap and is not a folder "
                                         "this package made; nothing was changed, move it or choose another --out")
                shutil.rmtree(old)
            os.rename(out, old)
            mark_temporary(old)  # ours now: only a marked (or manifest-exact) old folder is ever removed
        try:
            os.rename(tmp, out)
        except BaseException:
            if old:
                os.rename(old, out)
                os.remove(os.path.join(out, TMP_MARKER))
                old = None
            raise
        os.remove(os.path.join(out, TMP_MARKER))
    finally:
        if previous is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
    if old:
        shutil.rmtree(old, ignore_errors=True)
