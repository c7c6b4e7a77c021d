"""The toolbox's default Oustaloup filter, importable without numpy (CLI parsers, the paper's parameters).

Band ``(wb, wh) = (1e-2, 1e3)`` rad/s and order ``N = 5`` (``2N + 1 = 11`` zero/pole pairs): five
decades, enough for a contact loop sampled at a few milliseconds (its Nyquist frequency ``pi/dt`` is
785 rad/s at 4 ms).  The paper's settings (:mod:`foanalysis.paper.params`) import these values.
"""
__all__ = ["DEFAULT_BAND", "DEFAULT_ORDER"]

DEFAULT_BAND = (1e-2, 1e3)  # rad/s
DEFAULT_ORDER = 5
