"""The six controllers of Sec. 4.1 (Fig. 7/8) and the paper's numbers for them.

Every controller is a position-based impedance filter (:mod:`.impedance_filters`) driven by
``u = e_f - w - k_d e`` (the ``k_d e`` term lives inside the filter) with the adaptive compensation
force ``w = b_eff rho``:

* ``-ic``: no compensation (``w = 0``), elastic term ``k_d`` (eq. 3, eq. 6 with ``k_d``).
* ``-aic``: ``k_d = 0`` and the law of eq. 11 written in force units,
  ``w_k = w_{k-1} + sigma c_{k-1}`` with ``c = f_d - f_e``.  For the eq. 10 filter,
  ``w = b_d/(beta(1-beta)) rho`` and this is eq. 11 exactly
  (``rho_k = rho_{k-1} + sigma beta(1-beta) c_{k-1}/b_d``); for eq. 5/6 (``w = b_d rho``) it is the
  sampled form of eq. 7.
* ``fuzzy-``: the same law with ``sigma_k`` from the Table-1 scheduler, ``sigma_max`` = ``--sigma``.

The paper gives no ``k_d``; our default is the critically damped choice ``k_d = b_d^2/(4 m_d)``
(484 N/m for ``m_d = 1, b_d = 44``), held by :attr:`foanalysis.paper.params.ImpedanceParams.k_d`;
:data:`DEFAULT_K_D` is that value (kept for users of the name).
"""
from dataclasses import dataclass

from ...errors import ParameterError
from ..params import PAPER_DEFAULT

__all__ = ["ControllerSpec", "CONTROLLERS", "CONTROLLER_NAMES", "ADAPTIVE_NAMES", "get_controller", "PAPER_NUMBERS",
           "DEFAULT_K_D"]

DEFAULT_K_D = PAPER_DEFAULT.k_d  # b_d^2 / (4 m_d): critically damped IO impedance m_d s^2 + b_d s + k_d


@dataclass(frozen=True)
class ControllerSpec:
    """What distinguishes the six controllers.

    Attributes
    ----------
    name : str
        CLI name (``fo-aic``).
    label : str
        The paper's label (``FO-AIC``).
    fractional : bool
        FO impedance (else integer order).
    adaptive : bool
        Adaptive compensation of eq. 11 (else the elastic term ``k_d``).
    fuzzy : bool
        Update rate scheduled by Table 1.
    equation : str
        The paper's equations of the law, e.g. ``"eq. 6 + eq. 11"``.
    """

    name: str
    label: str
    fractional: bool
    adaptive: bool
    fuzzy: bool
    equation: str

    @property
    def elastic(self):
        """True for the non-adaptive controllers, which carry the ``k_d`` term."""
        return not self.adaptive


CONTROLLERS = {
    "io-ic": ControllerSpec("io-ic", "IO-IC", False, False, False, "eq. 3"),
    "io-aic": ControllerSpec("io-aic", "IO-AIC", False, True, False, "eq. 5 + eq. 11"),
    "fuzzy-io-aic": ControllerSpec("fuzzy-io-aic", "Fuzzy-IO-AIC", False, True, True, "eq. 5 + eq. 11 + Table 1"),
    "fo-ic": ControllerSpec("fo-ic", "FO-IC", True, False, False, "eq. 6 with k_d, rho = 0"),
    "fo-aic": ControllerSpec("fo-aic", "FO-AIC", True, True, False, "eq. 6 + eq. 11"),
    "fuzzy-fo-aic": ControllerSpec("fuzzy-fo-aic", "Fuzzy-FO-AIC", True, True, True, "eq. 6 + eq. 11 + Table 1"),
}
CONTROLLER_NAMES = tuple(CONTROLLERS)
ADAPTIVE_NAMES = tuple(n for n, c in CONTROLLERS.items() if c.adaptive)  # those whose sigma matters

# Sec. 4.1, Fig. 7 (overshoot above F_d = 30 N) and Fig. 8 (steady-state tracking error), as printed; the
# values (and the tolerances they are judged with) live in foanalysis.paper.claims, this is a view of them.
def _paper_numbers():
    from ..claims import FIG7_OVERSHOOT_N, FIG8_AIC, FIG8_IC

    return {c: {"figure_7_overshoot_N": FIG7_OVERSHOOT_N[c].value,
                "figure_8_steady_state_error_N": list(FIG8_IC.value) if CONTROLLERS[c].elastic else FIG8_AIC.value}
            for c in CONTROLLER_NAMES}


PAPER_NUMBERS = _paper_numbers()


def get_controller(name):
    """Return the :class:`ControllerSpec` for ``name`` (case-insensitive, ``_`` = ``-``).

    Parameters
    ----------
    name : str
        A controller name.

    Raises
    ------
    ParameterError
        Unknown name; the message lists the valid ones.
    """
    key = str(name).strip().lower().replace("_", "-")
    if key not in CONTROLLERS:
        raise ParameterError(f"controller must be one of {', '.join(CONTROLLER_NAMES)}, got {name!r}")
    return CONTROLLERS[key]
