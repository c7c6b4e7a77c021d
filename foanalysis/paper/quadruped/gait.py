"""Scenario timeline and foot reference trajectories: drop, settle, trot.

Timeline (all times in s from the release):

* ``0``: the robot is released with its feet ``drop_height`` above the ground, legs in the nominal
  stance pose (feet under the hips, hip-to-foot distance ``stand_height``).
* ``[0, t_walk)``: landing and settling, the references stay at the stance pose.
* ``[t_walk, t_end]``: trot, diagonal pairs (FL, RR) and (FR, RL) half a period apart.

Swing profile
-------------
The swing foot follows the MIT Cheetah swing trajectory: cubic Bezier interpolation
``b(s) = s^3 + 3 s^2 (1 - s) = 3 s^2 - 2 s^3`` between the lift-off and touch-down points *on the
ground* (world frame), and for the height two cubic Bezier halves up to ``swing_height`` and back
(Bledt et al., "MIT Cheetah 3: Design and Control of a Robust, Dynamic Quadruped Robot", IROS 2018,
Sec. V; the same curves as ``FootSwingTrajectory`` / ``Interpolate::cubicBezier`` of the open-source
MIT Cheetah software).  ``b'(0) = b'(1) = 0``: the foot leaves and meets the ground with zero
velocity relative to the ground, both horizontally and vertically.  In the hip frame, which moves
forward with the trunk at ``v = step_length / (duty period)``, the foot therefore lifts off and lands
with the stance velocity ``-v``: the reference velocity is continuous over the whole cycle.

Stance: the foot moves backward at ``-v`` (it stays still on the ground while the trunk advances)
at the constant height ``-stand_height``; the leg carries its share of the weight, so the joint PD
keeps it pressed onto the ground.  With ``duty > 0.5`` the two diagonal pairs overlap (double
support), so the load passes from one pair to the other gradually instead of in one sample.

The step length and swing height ramp up smoothly (smoothstep) over the first ``ramp_cycles``
periods, which starts pair (FL, RR) in mid-stance and (FR, RL) in mid-swing with no jump in the
reference.
"""
import math
from dataclasses import dataclass, asdict

import numpy as np

from ...errors import ParameterError, check_positive, check_range
from .model import DIMS

__all__ = ["TrotGait", "bezier_blend", "LOAD_RAMP"]

LOAD_RAMP = 0.15  # fraction of a stance over which a leg's load share rises (and falls)
# phase offsets of FL, FR, RL, RR: diagonal pairs in phase
_OFFSETS = np.array([0.0, 0.5, 0.5, 0.0])


def bezier_blend(s):
    """Cubic Bezier blend ``3 s^2 - 2 s^3`` with control points (0, 0, 1, 1), vectorised.

    Parameters
    ----------
    s : array_like
        Normalised time in [0, 1] (clipped).

    Returns
    -------
    ndarray
        ``b(s)``, with ``b(0) = 0``, ``b(1) = 1`` and ``b'(0) = b'(1) = 0`` (the MIT Cheetah
        swing interpolation, see the module docstring).
    """
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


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
        Stance fraction of the cycle, in (0, 1); default 0.6 (a trot with double support).
    step_length : float
        Stance sweep (m), in [0, 0.2]; default 0.08 m.
    swing_height : float
        Foot lift (m), in [0, 0.1]; default 0.05 m.
    stand_height : float
        Hip-to-foot distance of the stance (m), in (0.1, 0.38); default ``DIMS.stand_height``.
    ramp_cycles : float
        Cycles over which step length and lift ramp up from 0, >= 0; default 1.

    Raises
    ------
    ParameterError
        On a value outside its range, or a step that puts the foot out of the leg's reach.
    """

    t_walk: float = 1.0
    period: float = 0.5
    duty: float = 0.6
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
        reach = math.hypot(self._x_max(), self.stand_height)
        if reach >= DIMS.l_upper + DIMS.l_lower - 0.01:
            raise ParameterError(
                f"step_length/stand_height put the foot out of reach: hypot(step/2, height) must be "
                f"in (0, {DIMS.l_upper + DIMS.l_lower - 0.01:g}) m, got {reach:g}")

    def _x_max(self):
        # the swing x(s) = L (b(s) - 1/2) + v T_sw (b(s) - s) never leaves [-L/2, L/2] by more than
        # its largest overshoot, at s = 1/2 +- 1/(2 sqrt 3): (v T_sw) / (6 sqrt 3)
        return self.step_length / 2 + self.speed * (1 - self.duty) * self.period / (6 * math.sqrt(3))

    @property
    def speed(self):
        """Nominal forward speed ``step_length / (duty period)`` (m/s) at full amplitude."""
        return self.step_length / (self.duty * self.period)

    def as_dict(self):
        """Settings as a JSON-ready dict (the dataclass fields, the speed, the pairs, the swing curve)."""
        return asdict(self) | {"gait": "trot", "pairs": [["FL", "RR"], ["FR", "RL"]],
                               "speed_m_per_s": self.speed,
                               "swing_profile": "cubic Bezier, zero ground-relative velocity at lift-off and "
                                                "touch-down (MIT Cheetah 3, Bledt et al. 2018)"}

    def _amplitude(self, tw):
        if self.ramp_cycles == 0:
            return np.where(tw >= 0, 1.0, 0.0)
        return bezier_blend(tw / (self.ramp_cycles * self.period))  # smooth: no jump in reference velocity

    def _phase(self, t):
        t = np.asarray(t, dtype=float)
        tw = (t - self.t_walk)[..., None]
        # phase chosen so that pair (FL, RR) is in mid-stance at t_walk
        return tw, np.mod(tw / self.period + 0.5 * self.duty + _OFFSETS, 1.0)

    def position(self, t):
        """Foot references in the hip frame.

        Parameters
        ----------
        t : float or array_like
            Times (s).

        Returns
        -------
        ndarray, shape ``t.shape + (4, 2)``
            ``p[..., leg, (x, z)]`` for legs ``FL, FR, RL, RR``.
        """
        tw, phase = self._phase(t)
        a = self._amplitude(tw)
        stance = phase < self.duty
        s_st = phase / self.duty
        s_sw = (phase - self.duty) / (1.0 - self.duty)
        L, H = self.step_length, self.swing_height
        drift = self.speed * (1.0 - self.duty) * self.period  # trunk advance during one swing
        b = bezier_blend(s_sw)
        x_st = L * (0.5 - s_st)
        # ground-frame Bezier from lift-off to touch-down, minus the trunk's advance since lift-off
        x_sw = L * (b - 0.5) + drift * (b - s_sw)
        z_sw = H * np.where(s_sw < 0.5, bezier_blend(2.0 * s_sw), bezier_blend(2.0 - 2.0 * s_sw))
        x = a * np.where(stance, x_st, x_sw)
        z = -self.stand_height + a * np.where(stance, 0.0, z_sw)
        return np.stack((x, z), axis=-1)

    def velocity(self, t, dt=1e-5):
        """Reference velocities by a central difference of :meth:`position` (piecewise smooth).

        Parameters
        ----------
        t : float or array_like
            Times (s).
        dt : float
            Half-width of the central difference (s).

        Returns
        -------
        ndarray, shape ``t.shape + (4, 2)``
        """
        t = np.asarray(t, dtype=float)
        return (self.position(t + dt) - self.position(t - dt)) / (2 * dt)

    def load_share(self, t, ramp=LOAD_RAMP):
        """Share of the robot's weight each foot should carry (the desired force of eq. 4 / weight).

        Each leg's share rises and falls smoothly (:func:`bezier_blend`) over the first and last
        ``ramp`` fraction of its stance, so that with ``duty > 0.5`` the load passes from one
        diagonal pair to the other during double support instead of in one sample; the shares
        are normalised to sum to 1 at every instant (all four feet share equally before ``t_walk``).

        Parameters
        ----------
        t : float or array_like
            Times (s).
        ramp : float
            Fraction of the stance over which a share rises (and falls), in (0, 0.5].

        Returns
        -------
        ndarray, shape ``t.shape + (4,)``
            Non-negative shares summing to 1 over the legs.
        """
        ramp = check_range("ramp", ramp, 0.0, 0.5, hi_open=False)
        tw, phase = self._phase(t)
        s = np.clip(phase / self.duty, 0.0, 1.0)
        w = np.where(phase < self.duty, bezier_blend(s / ramp) * bezier_blend((1.0 - s) / ramp), 0.0)
        w = np.where(tw < 0, 1.0, w)
        return w / np.maximum(w.sum(axis=-1, keepdims=True), 1e-12)

    def landing_blend(self, t, ramp=LOAD_RAMP):
        """Weight with which the 3d run takes a foot's reference on the ground actually under the
        hip instead of the nominal one (:meth:`.cartesian.CartesianLegControl.ground_reference`).

        Over the swing it rises as :func:`bezier_blend` of the normalised swing time, from 0 at
        lift-off to 1 at touch-down; over the first ``ramp`` of the stance, while the leg's load
        share rises (:meth:`load_share`), it falls back to 0; 0 before ``t_walk``.

        Parameters
        ----------
        t : float or array_like
            Times (s).
        ramp : float
            Fraction of the stance over which the weight falls back, in (0, 0.5]; default the
            load ramp of :meth:`load_share`.

        Returns
        -------
        ndarray, shape ``t.shape + (4,)``
            In [0, 1]: 0 at lift-off and from ``ramp`` of the stance on, 1 at touch-down.
        """
        ramp = check_range("ramp", ramp, 0.0, 0.5, hi_open=False)
        tw, phase = self._phase(t)
        b = bezier_blend((phase - self.duty) / (1.0 - self.duty))
        b = np.where(phase < self.duty, 1.0 - bezier_blend(phase / (self.duty * ramp)), b)
        return np.where(tw < 0, 0.0, b)

    def in_stance(self, t):
        """Whether each leg's reference is in its stance part (always True before ``t_walk``).

        Parameters
        ----------
        t : float or array_like
            Times (s).

        Returns
        -------
        ndarray of bool, shape ``t.shape + (4,)``
        """
        tw, phase = self._phase(t)
        return (phase < self.duty) | (tw < 0)
