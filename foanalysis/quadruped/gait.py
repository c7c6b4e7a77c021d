"""Scenario timeline and foot reference trajectories: drop, settle, trot.

Timeline (all times in s from the release):

* ``0``: the robot is released with its feet ``drop_height`` above the ground, legs in the nominal
  stance pose (feet under the hips, hip-to-foot distance ``stand_height``).
* ``[0, t_walk)``: landing and settling, the references stay at the stance pose.
* ``[t_walk, t_end]``: trot, diagonal pairs (FL, RR) and (FR, RL) half a period apart.  Stance:
  the foot moves backward at constant speed over ``step_length``; swing: cycloidal forward motion
  and a ``(1 - cos)/2`` lift of ``swing_height`` (zero velocity at lift-off and touch-down).  The
  step length and swing height ramp up smoothly over the first ``ramp_cycles`` periods, which
  starts pair (FL, RR) in mid-stance and (FR, RL) in mid-swing with no jump in the reference.
"""
import math
from dataclasses import dataclass, asdict

import numpy as np

from ..errors import ParameterError, check_positive, check_range
from .model import DIMS

__all__ = ["TrotGait"]

# phase offsets of FL, FR, RL, RR: diagonal pairs in phase
_OFFSETS = np.array([0.0, 0.5, 0.5, 0.0])


@dataclass(frozen=True)
class TrotGait:
    """Trot reference for the four feet, in the hip frame (x forward, z up).

    Parameters
    ----------
    t_walk : float
        Start of the trot (s), > 0 (settling time after the drop).
    period : float
        Gait cycle (s), > 0; default 0.5 s (2 Hz trot).
    duty : float
        Stance fraction of the cycle, in (0, 1); default 0.5 (pure trot).
    step_length : float
        Stance sweep (m), in [0, 0.2]; default 0.08 m.
    swing_height : float
        Foot lift (m), in [0, 0.1]; default 0.05 m.
    stand_height : float
        Hip-to-foot distance of the stance (m), in (0.1, 0.38); default 0.30 m.
    ramp_cycles : float
        Cycles over which step length and lift ramp up from 0, >= 0; default 1.
    """

    t_walk: float = 1.0
    period: float = 0.5
    duty: float = 0.5
    step_length: float = 0.08
    swing_height: float = 0.05
    stand_height: float = DIMS.stand_height
    ramp_cycles: float = 1.0

    def __post_init__(self):
        check_positive("t_walk", self.t_walk)
        check_positive("period", self.period)
        check_range("duty", self.duty, 0.0, 1.0)
        check_range("step_length", self.step_length, 0.0, 0.2, lo_open=False, hi_open=False)
        check_range("swing_height", self.swing_height, 0.0, 0.1, lo_open=False, hi_open=False)
        check_range("stand_height", self.stand_height, 0.1, 0.38)
        check_positive("ramp_cycles", self.ramp_cycles, allow_zero=True)
        reach = math.hypot(self.step_length / 2, self.stand_height)
        if reach >= DIMS.l_upper + DIMS.l_lower - 0.01:
            raise ParameterError(
                f"step_length/stand_height put the foot out of reach: hypot(step/2, height) must be "
                f"in (0, {DIMS.l_upper + DIMS.l_lower - 0.01:g}) m, got {reach:g}")

    def as_dict(self):
        return asdict(self) | {"gait": "trot", "pairs": [["FL", "RR"], ["FR", "RL"]]}

    def _amplitude(self, tw):
        if self.ramp_cycles == 0:
            return np.where(tw >= 0, 1.0, 0.0)
        s = np.clip(tw / (self.ramp_cycles * self.period), 0.0, 1.0)
        return s * s * (3.0 - 2.0 * s)  # smoothstep: no jump in reference velocity

    def position(self, t):
        """Foot references ``p[..., leg, (x, z)]`` at times ``t`` (scalar or array), vectorised."""
        t = np.asarray(t, dtype=float)
        tw = (t - self.t_walk)[..., None]
        a = self._amplitude(tw)
        # phase chosen so that pair (FL, RR) is in mid-stance at t_walk
        phase = np.mod(tw / self.period + 0.5 * self.duty + _OFFSETS, 1.0)
        stance = phase < self.duty
        s_st = phase / self.duty
        s_sw = (phase - self.duty) / (1.0 - self.duty)
        L, H = self.step_length, self.swing_height
        x_st = L * (0.5 - s_st)
        x_sw = L * (-0.5 + s_sw - np.sin(2 * np.pi * s_sw) / (2 * np.pi))
        z_sw = H * 0.5 * (1.0 - np.cos(2 * np.pi * s_sw))
        x = a * np.where(stance, x_st, x_sw)
        z = -self.stand_height + a * np.where(stance, 0.0, z_sw)
        return np.stack((x, z), axis=-1)

    def velocity(self, t, dt=1e-5):
        """Reference velocities by a central difference of :meth:`position` (piecewise smooth)."""
        t = np.asarray(t, dtype=float)
        return (self.position(t + dt) - self.position(t - dt)) / (2 * dt)

    def in_stance(self, t):
        """Boolean ``[..., leg]``: the reference is in its stance part (always True before t_walk)."""
        t = np.asarray(t, dtype=float)
        tw = (t - self.t_walk)[..., None]
        phase = np.mod(tw / self.period + 0.5 * self.duty + _OFFSETS, 1.0)
        return (phase < self.duty) | (tw < 0)
