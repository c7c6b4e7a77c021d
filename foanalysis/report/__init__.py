"""`foanalysis report`: the paper's figures and claims reproduced and checked, in ``reports/``.

The report is built section by section (one module each); every section returns a
:class:`Section` with its markdown, the numbers it states and its claims.  The whole report is
written into a temporary folder beside the destination and moved into place only when complete,
so a failed run leaves the previous report untouched.
"""
from .build import Section, build_report

__all__ = ["Section", "build_report"]
