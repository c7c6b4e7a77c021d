"""The recorded result of one quadruped run (:func:`~foanalysis.paper.quadruped.run.run_quadruped`)."""
from dataclasses import dataclass, field

import numpy as np

from ...errors import check_positive
from .model import LEGS

__all__ = ["QuadrupedResult"]


@dataclass
class QuadrupedResult:
    """Recorded run: traces at the physics step, metrics, settings.

    Parameters
    ----------
    controller : str
        ``"pd"`` or ``"fo"``.
    t : ndarray, shape (n,)
        Times (s) at the end of each physics step.
    forces : ndarray, shape (n, 4, 3)
        World-frame ground force on each foot (``FL, FR, RL, RR``), from ``mj_contactForce``.
    torques : ndarray, shape (n, 4, 2)
        Total actuator torque on (hip, knee) of each leg (``qfrc_actuator``).
    trunk : ndarray, shape (n, 3)
        Trunk x, z (m) and pitch (rad) (the 3d model's largest roll is ``metrics["roll_max_abs_rad"]``).
    metrics : dict
    settings : dict
    qpos : ndarray, shape (n_ctrl, nq)
        MuJoCo ``qpos`` at the end of every control period (for rendering frames).
    stance : ndarray of bool, shape (n, 4)
        Scheduled stance of each leg at each physics sample (the gait's reference).
    """

    controller: str
    t: np.ndarray
    forces: np.ndarray
    torques: np.ndarray
    trunk: np.ndarray
    metrics: dict
    settings: dict = field(default_factory=dict)
    qpos: np.ndarray = None
    stance: np.ndarray = None

    SUMMARY_KEYS = ("weight_balance", "contacts_per_stance", "peak_force", "mean_stance_peak", "tracking_rms")

    def summary(self):
        """The issue-16 numbers of this run: ``weight_balance``, ``contacts_per_stance``,
        ``peak_force`` (N, walking), ``mean_stance_peak`` (N), ``tracking_rms`` (m, free air),
        plus ``contacts_per_stance_max``, ``trunk_contact``, ``walk_distance_m`` and ``fell``."""
        keys = self.SUMMARY_KEYS + ("contacts_per_stance_max", "trunk_contact", "walk_distance_m", "fell")
        return {k: self.metrics.get(k) for k in keys}

    @property
    def normal_forces(self):
        """Vertical (normal, flat floor) force per leg, shape (n, 4)."""
        return self.forces[..., 2]

    def __iter__(self):  # python-control habit: t, y = result
        return iter((self.t, self.normal_forces))

    def decimated(self, output_dt=0.004):
        """Peak-preserving decimation: max of the normal force over each ``output_dt`` window.

        Returns ``(t_out, f_out)`` with ``t_out`` the window end times; a plain sub-sampling
        would miss impact peaks that last a few ms.

        Parameters
        ----------
        output_dt : float
            Output sample period (s), > 0; rounded to a multiple of the physics step.
        """
        dt = self.settings["timestep"]
        k = max(1, int(round(check_positive("output_dt", output_dt) / dt)))
        n = (len(self.t) // k) * k
        f = self.normal_forces[:n].reshape(-1, k, 4).max(axis=1)
        return self.t[k - 1:n:k], f

    def as_dict(self, output_dt=0.004):
        """JSON-ready dict: ``controller``, ``t``, ``forces`` per leg (decimated), ``metrics``.

        Parameters
        ----------
        output_dt : float
            Output sample period of the traces (s), see :meth:`decimated`.
        """
        t, f = self.decimated(output_dt)
        return {
            "controller": self.controller,
            "t": np.round(t, 6).tolist(),
            "forces": {leg: np.round(f[:, j], 4).tolist() for j, leg in enumerate(LEGS)},
            "output_dt_s": float(output_dt),
            "trace": "vertical ground force per foot (N); each sample is the max over its output_dt window "
                     "of the 1 ms physics samples",
            "metrics": self.metrics,
            "settings": self.settings,
        }
