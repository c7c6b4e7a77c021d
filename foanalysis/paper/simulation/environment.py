"""Environment stiffness profiles ``k_e(t)`` and desired-force profiles ``f_d(t)`` (Sec. 3.2, 4.1).

All profiles are vectorised functions of time (numpy arrays in, arrays out).  The environment is a
unilateral spring at ``x_e = 0``: the contact force, positive in compression, is
``f_e = k_e(t) max(x - x_e, 0)``.

Stiffness profiles
------------------
``paper``  ``k_e = 8000 + 800 sin(pi t / 2)`` N/m (Sec. 4.1).
``step``   Fig. 9, first event: ``k_low = 8000`` until ``t_step = 4 s``, then ``k_high = 20000``.
``ramp``   Fig. 9, second event: ``k_low`` until 6 s, linear rise to ``k_high`` at 8 s, then held.
``constant``  ``k_e = k_low`` (used by the stability checks).
``fig9``   Fig. 9 as one run: the ``step`` to ``k_high`` at 4 s, then over 6-8 s a linear rise by the
           same increase again, to ``2 k_high - k_low`` (the paper does not print the rise's end
           value; the toolkit's Fig. 9 runs the two events apart, this profile is the other reading).

The paper does not print the high stiffness of Fig. 9; ``k_high = 20000`` N/m (2.5 x the mean
of Sec. 4.1) is our documented choice.

Force profiles (Fig. 3)
-----------------------
``step``   ``f_d = F_d`` (30 N) from t = 0.
``slope``  ``f_d = F_d + slope_rate t`` with ``slope_rate = 4 N/s``.
``sine``   ``f_d = F_d + sine_amplitude sin(2 pi sine_freq t)``, 5 N at 0.5 Hz.
The paper gives no numbers for its slope and sine; these are documented choices.
"""
import numpy as np

from ...errors import ParameterError, check_positive, check_real
from ..params import PAPER_SCENARIO

__all__ = [
    "STIFFNESS_PROFILES",
    "FORCE_PROFILES",
    "stiffness_profile",
    "force_profile",
]

STIFFNESS_PROFILES = ("paper", "step", "ramp", "constant", "fig9")
FORCE_PROFILES = ("step", "slope", "sine")


def stiffness_profile(name="paper", k_mean=PAPER_SCENARIO.k_e, k_amplitude=PAPER_SCENARIO.k_e_amplitude, k_high=20000.0,
                      t_step=4.0, t_ramp=(6.0, 8.0)):
    """Return ``k_e(t)`` for a named profile (vectorised in ``t``).

    Parameters
    ----------
    name : {"paper", "step", "ramp", "constant", "fig9"}
        Profile, see the module docstring.
    k_mean : float
        Mean / low stiffness in N/m (8000, Sec. 4.1).
    k_amplitude : float
        Ripple amplitude of the ``paper`` profile (800 N/m).
    k_high : float
        High stiffness of the Fig. 9 profiles (20000 N/m, our choice).
    t_step : float
        Time of the stiffness step (4 s, Fig. 9).
    t_ramp : (float, float)
        Start and end of the stiffness rise (6 s, 8 s; Fig. 9).

    Returns
    -------
    callable
        ``k_e(t) -> ndarray`` with the shape of ``t``.

    Raises
    ------
    ParameterError
        Unknown name, non-positive stiffness or a reversed ramp.
    """
    k_mean = check_positive("k_mean", k_mean)
    k_amplitude = check_positive("k_amplitude", k_amplitude, allow_zero=True)
    k_high = check_positive("k_high", k_high)
    if k_amplitude >= k_mean:
        raise ParameterError(f"k_amplitude must be in [0, k_mean={k_mean:g}) so that k_e > 0, got {k_amplitude:g}")
    t_step = check_real("t_step", t_step)
    t0, t1 = (check_real("t_ramp", v) for v in t_ramp)
    if not t1 > t0:
        raise ParameterError(f"t_ramp must be (start, end) with end > start, got ({t0:g}, {t1:g})")
    if name == "paper":
        return lambda t: k_mean + k_amplitude * np.sin(np.pi * np.asarray(t, dtype=float) / 2.0)
    if name == "step":
        return lambda t: np.where(np.asarray(t, dtype=float) < t_step, k_mean, k_high)
    if name == "ramp":
        return lambda t: k_mean + (k_high - k_mean) * np.clip((np.asarray(t, dtype=float) - t0) / (t1 - t0), 0.0, 1.0)
    if name == "constant":
        return lambda t: np.full(np.shape(t), k_mean, dtype=float)
    if name == "fig9":
        def k_e(t):
            t = np.asarray(t, dtype=float)
            rise = (k_high - k_mean) * np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
            return np.where(t < t_step, k_mean, k_high + rise)
        return k_e
    raise ParameterError(f"environment must be one of {', '.join(STIFFNESS_PROFILES)}, got {name!r}")


def force_profile(name="step", F_d=PAPER_SCENARIO.F_d, slope_rate=4.0, sine_amplitude=5.0, sine_freq=0.5):
    """Return the desired force ``f_d(t)`` in N (positive = compression), vectorised in ``t``.

    Parameters
    ----------
    name : {"step", "slope", "sine"}
        Profile of Fig. 3 (see the module docstring).
    F_d : float
        Step value, 30 N (Sec. 4.1).
    slope_rate : float
        N/s of the slope profile.
    sine_amplitude, sine_freq : float
        Amplitude (N) and frequency (Hz) of the sine profile.

    Raises
    ------
    ParameterError
        Unknown name or non-finite values.
    """
    F_d = check_real("F_d", F_d)
    slope_rate = check_real("slope_rate", slope_rate)
    sine_amplitude = check_real("sine_amplitude", sine_amplitude)
    sine_freq = check_positive("sine_freq", sine_freq)
    if name == "step":
        return lambda t: np.full(np.shape(t), F_d, dtype=float)
    if name == "slope":
        return lambda t: F_d + slope_rate * np.asarray(t, dtype=float)
    if name == "sine":
        return lambda t: F_d + sine_amplitude * np.sin(2.0 * np.pi * sine_freq * np.asarray(t, dtype=float))
    raise ParameterError(f"force must be one of {', '.join(FORCE_PROFILES)}, got {name!r}")
