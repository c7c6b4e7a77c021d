"""The paper's derivation chain (eq. 1-20) regenerated with sympy, printed beside derived.

Modules: :mod:`.model` (symbols, sign convention, helpers), :mod:`.prelim` (eq. 1-9),
:mod:`.chain` (eq. 10-20), :mod:`.variants` (sigma bounds under each choice),
:mod:`.render` (the dict of ``foanalysis derive --json`` and the markdown).
"""
from .render import derivation_markdown, derivation_result, derivation_steps

__all__ = ["derivation_result", "derivation_markdown", "derivation_steps", "derivation_step"]


def derivation_step(equation):
    """The :class:`~.model.Step` of one printed equation (``"1"`` .. ``"20"``), computed alone.

    Parameters
    ----------
    equation : int or str
        The paper's equation number, 1-20.

    Raises
    ------
    ParameterError
        If ``equation`` is not one of "1" .. "20".
    """
    from ...errors import ParameterError
    from .chain import CHAIN
    from .prelim import PRELIM

    funcs = {**PRELIM, **CHAIN}
    key = str(equation)
    if key not in funcs:
        raise ParameterError(f"equation must be one of 1..20, got {equation!r}")
    return funcs[key]()
