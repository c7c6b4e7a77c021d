"""The quick report, built once per test session, in this process, with its sections and figures kept.

Every report test reads this one build: the links and numbers of ``index.md``, the captions against
the lines actually drawn (the Figure objects), the sections' numbers.  Building it once instead of
once per module (and the caption modules' own section builds) takes a minute off the suite.
"""
import importlib
from dataclasses import dataclass

import pytest


@dataclass
class QuickBuild:
    """One ``build_report(quick=True)`` and what it drew.

    Attributes
    ----------
    folder : pathlib.Path
        The report folder (``index.md``, ``numbers.json``, ``figures/``).
    numbers : dict
        What ``build_report`` returned (the content of ``numbers.json``).
    sections : dict
        Section module name -> the :class:`foanalysis.report.section.Section` it built.
    figures : dict
        Figure name (as in ``figures/<name>.png``) -> the matplotlib Figure drawn.
    """

    folder: object
    numbers: dict
    sections: dict
    figures: dict


@pytest.fixture(scope="session")
def quick_build(tmp_path_factory):
    """The session's quick report (in this process, one section after the other)."""
    import matplotlib

    matplotlib.use("Agg")
    from foanalysis.report import build_report
    from foanalysis.report.build import SECTIONS
    from foanalysis.report.section import ReportContext

    sections, figures = {}, {}
    save = ReportContext.figure

    def keep(self, fig, name, svg=False):
        figures[name] = fig
        return save(self, fig, name, svg)

    mp = pytest.MonkeyPatch()
    mp.setattr(ReportContext, "figure", keep)
    for name in SECTIONS:
        module = importlib.import_module(f"foanalysis.report.{name}")

        def build(ctx, _build=module.build, _name=name):
            sections[_name] = _build(ctx)
            return sections[_name]

        mp.setattr(module, "build", build)
    out = tmp_path_factory.mktemp("quick") / "reports"
    try:
        numbers = build_report(str(out), quick=True, progress=lambda m: None, jobs=1)
    finally:
        mp.undo()
    return QuickBuild(out, numbers, sections, figures)
