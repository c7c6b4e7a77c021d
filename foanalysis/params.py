"""Validated parameter sets; the paper's Sec. 4.1 values are the default scenario.

Units are SI throughout: masses in kg, impedance mass ``m_d`` in N s^2/m (for
``alpha`` other than 2 its unit is N s^alpha/m, see :mod:`foanalysis.impedance`),
damping in N s/m, stiffness in N/m, times in s, forces in N.
"""
from dataclasses import dataclass, asdict, replace

from .errors import check_positive, check_range, check_real

__all__ = ["ImpedanceParams", "ContactScenario", "PAPER_DEFAULT", "PAPER_SCENARIO"]


@dataclass(frozen=True)
class ImpedanceParams:
    """Parameters of the FO impedance ``m_d s^alpha + b_d (s + rho)`` (eq. 6).

    Parameters
    ----------
    m_d : float
        Desired (generalised) mass, > 0.  Paper: 1.
    b_d : float
        Desired damping, > 0.  Paper: 44 N s/m.
    alpha : float
        Fractional order, in (0, 2]; the paper uses (1, 2), 1.3 by default
        (``beta = alpha - 1 = 0.3``, Sec. 4.1).
    rho : float
        Constant damping compensation used for frequency responses (eq. 6); 0 by default.
    k_d : float
        Desired stiffness of the non-adaptive controllers (eq. 3), >= 0.  The paper gives
        none for Sec. 4.1; 0 means no elastic term.

    Raises
    ------
    ParameterError
        On a value outside its range, or NaN/inf.
    """

    m_d: float = 1.0
    b_d: float = 44.0
    alpha: float = 1.3
    rho: float = 0.0
    k_d: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "m_d", check_positive("m_d", self.m_d))
        object.__setattr__(self, "b_d", check_positive("b_d", self.b_d))
        object.__setattr__(self, "alpha", check_range("alpha", self.alpha, 0, 2, hi_open=False))
        object.__setattr__(self, "rho", check_real("rho", self.rho))
        object.__setattr__(self, "k_d", check_positive("k_d", self.k_d, allow_zero=True))

    @property
    def beta(self):
        """The paper's percentage factor ``beta = alpha - 1`` (Sec. 3.2)."""
        return self.alpha - 1.0

    def replace(self, **changes):
        """Return a copy with ``changes`` applied (validated again).

        Parameters
        ----------
        **changes
            Fields to change, e.g. ``alpha=1.5``.
        """
        return replace(self, **changes)

    def as_dict(self):
        return asdict(self)


@dataclass(frozen=True)
class ContactScenario:
    """The 1-DOF contact scenario of Sec. 4.1.

    Parameters
    ----------
    m : float
        True robot mass, 0.8 kg.
    m_hat : float
        Model (estimated) mass, 1 kg.
    c_v, F_c : float
        Viscous (1 N s/m) and Coulomb (3 N) friction, ``F_f = -sign(v)(c_v |v| + F_c)``.
    T : float
        Controller sample period, 4 ms.
    k_e : float
        Mean environment stiffness, 8000 N/m (``k_e(t) = 8000 + 800 sin(pi t / 2)``).
    k_e_amplitude : float
        Amplitude of the stiffness ripple, 800 N/m.
    F_d : float
        Desired force step, 30 N.
    sigma_min, sigma_max : float
        Range of the update rate ``sigma``: [0, 0.05].
    """

    m: float = 0.8
    m_hat: float = 1.0
    c_v: float = 1.0
    F_c: float = 3.0
    T: float = 0.004
    k_e: float = 8000.0
    k_e_amplitude: float = 800.0
    F_d: float = 30.0
    sigma_min: float = 0.0
    sigma_max: float = 0.05

    def __post_init__(self):
        for name in ("m", "m_hat", "T", "k_e"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("c_v", "F_c", "k_e_amplitude", "sigma_min", "sigma_max"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name), allow_zero=True))
        object.__setattr__(self, "F_d", check_real("F_d", self.F_d))
        if self.sigma_min > self.sigma_max:
            raise_range = f"[0, sigma_max={self.sigma_max:g}]"
            from .errors import ParameterError
            raise ParameterError(f"sigma_min must be in {raise_range}, got {self.sigma_min:g}")

    def replace(self, **changes):
        """Return a copy with ``changes`` applied (validated again).

        Parameters
        ----------
        **changes
            Fields to change, e.g. ``k_e=9000.0``.
        """
        return replace(self, **changes)

    def as_dict(self):
        return asdict(self)


PAPER_DEFAULT = ImpedanceParams()
PAPER_SCENARIO = ContactScenario()
