"""A report section, what every section is given, and the building of one section by name.

Every section module of :mod:`foanalysis.report` has ``TITLE`` and ``build(ctx) -> Section``; this
module builds one of them, in the report's process or in a worker (:mod:`.workers`).
"""
import os
import sys
import time
from dataclasses import dataclass, field

__all__ = ["Section", "ReportContext", "build_section", "progress_printer"]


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



def progress_printer(stream):
    """A ``progress(msg)`` callable writing ``[  12.3 s] msg`` lines (seconds since this call).

    Parameters
    ----------
    stream : file-like
        Where the lines go (stderr for the CLI), flushed after each.
    """
    t0 = time.monotonic()

    def progress(msg):
        stream.write(f"[{time.monotonic() - t0:6.1f} s] {msg}\n")
        stream.flush()

    return progress



def build_section(name, folder, quick):
    """Build one section in a worker process (progress lines go to that process's stderr); in the full
    report, a section the same code built before is read from :mod:`.section_cache`.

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
    progress = progress_printer(sys.stderr)
    progress(f"section: {module.TITLE}")
    ctx = ReportContext(folder=folder, quick=quick, progress=progress)
    if quick:  # the quick report builds every section; the full one reads a section its code built before
        return module.build(ctx)
    from .section_cache import cached_section

    return cached_section(name, ctx, module.build)
