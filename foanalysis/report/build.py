"""Report assembly: sections -> index.md + numbers.json + figures, written atomically."""
import json
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field

from .manifest import (MANIFEST, OLD_PREFIX, TMP_PREFIX, TMP_MARKER, check_destination,
                       mark_temporary, remove_stale_temporaries, write_manifest)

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
            "quadruped_section", "study_section"]


@dataclass
class Section:
    """One report section: markdown body, the numbers it states, its claims and figures.

    Attributes
    ----------
    key : str
        Its key in ``numbers.json``.
    title : str
        Heading.
    markdown : str
        Body.
    numbers : dict
        The numbers the section states.
    claims : list of dict
        Its claims (:func:`foanalysis.paper.claims.make_claim`).
    regenerate : list of (str, str)
        ``(command, what it regenerates)`` for the "How to regenerate" list.
    """

    key: str
    title: str
    markdown: str
    numbers: dict = field(default_factory=dict)
    claims: list = field(default_factory=list)
    regenerate: list = field(default_factory=list)


@dataclass
class ReportContext:
    """What every section gets: the (temporary) output folder, the quick flag, a progress printer.
    Sections are independent of each other, so they can be built in parallel.

    Attributes
    ----------
    folder : str
        The temporary output folder.
    quick : bool
        Coarse grids and shorter runs (``--quick``).
    progress : callable
        ``progress(msg)`` prints a progress line.
    """

    folder: str
    quick: bool
    progress: object

    def figure(self, fig, name, svg=False):
        """Save ``fig`` as ``figures/<name>.png`` deterministically; return the relative path.

        With ``svg`` (full report only) a vector copy ``figures/<name>.svg`` is written too; link it
        with :meth:`svg_link`.

        Parameters
        ----------
        fig : matplotlib.figure.Figure
            The figure.
        name : str
            File name without extension.
        svg : bool
            Also write the vector copy (full report only).
        """
        os.makedirs(os.path.join(self.folder, "figures"), exist_ok=True)
        rel = f"figures/{name}.png"
        fig.savefig(os.path.join(self.folder, rel), dpi=110, metadata={"Software": None})
        if svg and not self.quick:  # vector copies only in the full report
            fig.savefig(os.path.join(self.folder, f"figures/{name}.svg"), metadata={"Date": None, "Creator": None})
        return rel

    def svg_link(self, rel_png):
        """Markdown link to the vector copy of a figure, or '' in quick mode (not written there).

        Parameters
        ----------
        rel_png : str
            The figure's relative path, as :meth:`figure` returned it.
        """
        return "" if self.quick else f"(vector version: [{rel_png[:-4]}.svg]({rel_png[:-4]}.svg))"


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
        why = (f"{c['tolerance']}. " if c.get("tolerance") else "") + c["reason"]
        cells = [str(i), c["claim"], c.get("source", ""), c["paper"], c["ours"], verdict, why]
        rows.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(rows)


def _counts_line(claims):
    from ..paper.claims import count_verdicts

    counts = count_verdicts(claims)
    parts = []
    for kind, label in (("paper", "Claims of the paper"), ("toolkit", "Checks of the toolkit's own models")):
        n = sum(counts[kind].values())
        parts.append(f"**{label}: {n}; " + "; ".join(f"{v}: {k}" for v, k in counts[kind].items()) + ".**")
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


def _progress_printer(stream):
    t0 = time.monotonic()

    def progress(msg):
        stream.write(f"[{time.monotonic() - t0:6.1f} s] {msg}\n")
        stream.flush()

    return progress


def build_section(name, folder, quick):
    """Build one section in a worker process (progress lines go to that process's stderr).

    Parameters
    ----------
    name : str
        Module name of the section in :mod:`foanalysis.report`.
    folder : str
        Folder the section writes its figures to.
    quick : bool
        Coarse grids and shorter runs.

    Returns
    -------
    Section
    """
    import importlib

    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "foanalysis"
    module = importlib.import_module(f"foanalysis.report.{name}")
    progress = _progress_printer(sys.stderr)
    progress(f"section: {module.TITLE}")
    return module.build(ReportContext(folder=folder, quick=quick, progress=progress))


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
    progress = progress or _progress_printer(sys.stderr)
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
            ctx = ReportContext(folder=tmp, quick=quick, progress=progress)
            built = []
            for name in names:
                module = importlib.import_module(f"foanalysis.report.{name}")
                progress(f"section: {module.TITLE}")
                built.append(module.build(ctx))
        numbers = {
            "generator": "foanalysis report" + (" --quick" if quick else ""),
            "quick": quick,
            "sections": {s.key: s.numbers for s in built},
            "claims": [c for s in built for c in s.claims],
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
                shutil.rmtree(old)
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except BaseException:
            if old:
                os.rename(old, out)
                old = None
            raise
        os.remove(os.path.join(out, TMP_MARKER))
    finally:
        if previous is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
    if old:
        shutil.rmtree(old, ignore_errors=True)
