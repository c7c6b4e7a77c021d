"""Validated parameter sets; the paper's Sec. 4.1 values are the default scenario.

Units are SI throughout: masses in kg, impedance mass ``m_d`` in N s^2/m (for
``alpha`` other than 2 its unit is N s^alpha/m, see :mod:`foanalysis.paper.impedance`),
damping in N s/m, stiffness in N/m, times in s, forces in N.

The two parameter sets :data:`PAPER_DEFAULT` and :data:`PAPER_SCENARIO` are the source of the paper's
Sec. 4.1 values that the modules use as defaults (the simulator and its fuzzy scheduler, the stability
bounds and regions, the derivation's numbers, the claims, the CLI, the studies, the report), and
``tests/paper/test_params.py`` scans those modules for literal copies.  Values beyond Sec. 4.1's parameter
list stay where they are stated (the printed figure numbers in :mod:`foanalysis.paper.claims`, the
quadruped of Sec. 4.2 below).  The toolkit's own light defaults live here too, so the CLI reads them
without numpy: the Oustaloup filter (:data:`DEFAULT_BAND`, :data:`DEFAULT_ORDER`) and the sweep
ranges (:data:`SWEEP_RANGES`).
"""
import functools
from dataclasses import dataclass, asdict, replace

from ..approx.defaults import DEFAULT_BAND, DEFAULT_ORDER  # the toolbox's Oustaloup filter, as the paper uses it
from ..deprecation import warn_renamed
from ..errors import ParameterError, check_positive, check_range, check_real

__all__ = ["ImpedanceParams", "ContactScenario", "PAPER_DEFAULT", "PAPER_SCENARIO", "QUADRUPED_IMPEDANCE",
           "DEFAULT_BAND", "DEFAULT_ORDER", "SWEEP_RANGES"]

# b_d^2 / (4 m_d) at the paper's m_d = 1, b_d = 44: the critically damped IO impedance m_d s^2 + b_d s + k_d
# (the paper states no k_d for Sec. 4.1; this is our choice, see foanalysis.paper.simulation.controllers).
_K_D_CRITICAL = 44.0**2 / 4.0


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
        Constant damping compensation used for frequency responses (eq. 6); 0 by default.  The
        contact simulator does not use it (its adaptive controllers start from ``rho = 0``) and
        warns when it is not 0.
    k_d : float
        Desired stiffness of the non-adaptive controllers IO-IC and FO-IC (eq. 3, eq. 6 with
        ``k_d``), >= 0; the simulator reads it.  The paper gives none for Sec. 4.1: the default is
        the critically damped ``b_d^2/(4 m_d) = 484`` N/m of the default ``m_d``, ``b_d`` (a fixed
        number, not recomputed when ``m_d``/``b_d`` change); 0 means no elastic term.  The FO
        impedance of eq. 6 (:func:`foanalysis.paper.impedance.fo_impedance_system`) has no ``k_d``;
        :func:`foanalysis.paper.impedance.io_admittance` (eq. 3) includes it.

    Raises
    ------
    ParameterError
        On a value outside its range, or NaN/inf.
    """

    m_d: float = 1.0
    b_d: float = 44.0
    alpha: float = 1.3
    rho: float = 0.0
    k_d: float = _K_D_CRITICAL

    def __post_init__(self):
        object.__setattr__(self, "m_d", check_positive("m_d", self.m_d))
        object.__setattr__(self, "b_d", check_positive("b_d", self.b_d))
        object.__setattr__(self, "alpha", check_range("alpha", self.alpha, 0, 2, hi_open=False))
        object.__setattr__(self, "rho", check_real("rho", self.rho))
        object.__setattr__(self, "k_d", check_positive("k_d", self.k_d, allow_zero=True))

    @property
    def beta(self):
        """The paper's percentage factor ``beta = alpha - 1`` (Sec. 3.2), on the decimal value.

        ``alpha = 1.3`` gives ``beta = 0.3`` exactly (the float ``1.3 - 1.0`` is
        0.30000000000000004): the value a user writes as ``--beta 0.3``.
        """
        from decimal import Decimal

        return float(Decimal(repr(self.alpha)) - 1)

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
    dt : float
        Controller sample period, 4 ms (the paper's ``T`` of eq. 10-20; ``T`` is accepted as a
        deprecated keyword and attribute).
    k_e : float
        Mean environment stiffness, 8000 N/m (``k_e(t) = 8000 + 800 sin(pi t / 2)``).
    k_e_amplitude : float
        Amplitude of the stiffness ripple, 800 N/m.
    F_d : float
        Desired force step, 30 N.
    sigma_min, sigma_max : float
        Range of the update rate ``sigma``: [0, 0.05] (Sec. 4.1).  ``sigma_max`` is the default
        ``sigma`` of the simulations (the constant rate of IO-AIC/FO-AIC, the top of the fuzzy
        schedule); ``sigma_min`` is the bottom of the fuzzy schedule (Table 1's NB maps to it).
    """

    m: float = 0.8
    m_hat: float = 1.0
    c_v: float = 1.0
    F_c: float = 3.0
    dt: float = 0.004
    k_e: float = 8000.0
    k_e_amplitude: float = 800.0
    F_d: float = 30.0
    sigma_min: float = 0.0
    sigma_max: float = 0.05

    def __post_init__(self):
        for name in ("m", "m_hat", "dt", "k_e"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("c_v", "F_c", "k_e_amplitude", "sigma_min", "sigma_max"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name), allow_zero=True))
        object.__setattr__(self, "F_d", check_real("F_d", self.F_d))
        if self.sigma_min > self.sigma_max:
            raise ParameterError(f"sigma_min must be in [0, sigma_max={self.sigma_max:g}], got {self.sigma_min:g}")

    @property
    def T(self):
        """Deprecated spelling of :attr:`dt`."""
        warn_renamed("T", "dt", "ContactScenario", stacklevel=2)
        return self.dt

    def replace(self, **changes):
        """Return a copy with ``changes`` applied (validated again; ``T`` is a deprecated ``dt``).

        Parameters
        ----------
        **changes
            Fields to change, e.g. ``k_e=9000.0``.
        """
        if "T" in changes:
            warn_renamed("T", "dt", "ContactScenario.replace()")
            changes["dt"] = changes.pop("T")
        return replace(self, **changes)

    def as_dict(self):
        return asdict(self)


def _accept_old_T(cls):
    """Let ``ContactScenario(T=...)`` keep working (DeprecationWarning) beside the field ``dt``."""
    init = cls.__init__

    @functools.wraps(init)
    def __init__(self, *args, **kwargs):
        if "T" in kwargs:
            if "dt" in kwargs:
                raise TypeError("ContactScenario() got both 'T' (deprecated) and 'dt'")
            warn_renamed("T", "dt", "ContactScenario()")
            kwargs["dt"] = kwargs.pop("T")
        init(self, *args, **kwargs)

    cls.__init__ = __init__
    return cls


ContactScenario = _accept_old_T(ContactScenario)


PAPER_DEFAULT = ImpedanceParams()
PAPER_SCENARIO = ContactScenario()
# Sec. 4.2, the quadruped's FO impedance at the feet (the printed "beta = 1.7" read as the order alpha)
QUADRUPED_IMPEDANCE = ImpedanceParams(m_d=1.0, b_d=50.0, alpha=1.7, k_d=1000.0)

# The Oustaloup filter when none is given (the paper states none) is the toolbox's default, DEFAULT_BAND
# and DEFAULT_ORDER of foanalysis.approx.defaults (imported above): a decade under the contact dynamics
# to above the 4 ms sample rate's Nyquist pi/dt = 785 rad/s.
# Default ranges of the batched stability sweeps (foanalysis.paper.simulation.sweep_stability and
# ``foanalysis simulate sweep``): sigma from 0 to twice the exact bound at the paper's values (0.19), beta
# across (0, 1).  Here for the same reason: the CLI's help reads them without numpy.
SWEEP_RANGES = {"sigma": (0.0, 0.4), "beta": (0.05, 0.95)}
