"""Controllers of Sec. 4.2: joint PD, and the FO impedance ``m_d s^alpha + b_d s + k_d`` at the feet.

Reading of the paper's "beta = 1.7"
-----------------------------------
Sec. 4.2 prints "the order beta is selected as 1.7".  Everywhere else ``beta = alpha - 1`` is the
percentage factor of eq. 9 and must lie in (0, 1) (Sec. 3.2), so 1.7 cannot be a beta; it is the
order ``alpha`` of ``m_d s^alpha`` (in (1, 2), eq. 6), i.e. ``beta = 0.7``.  We take ``alpha = 1.7``.

Three realisations of the FO impedance (eq. 6 with the stiffness of eq. 3, rho = 0)
-----------------------------------------------------------------------------------
Per foot and per Cartesian axis (x, z of the hip frame), with ``D^alpha`` the Grunwald-Letnikov
derivative (eq. 1-2; Lubich's weights with ``scheme``) over the 4 ms control samples, full memory,
lower terminal at the release:

* **cartesian** (the default): ``F = -(m_d D^(alpha-1) edot + b_d edot + k_d e)`` on the measured
  foot velocity, its newest GL term inside MuJoCo's foot actuators (:class:`FOVelocityImpedance`;
  :mod:`foanalysis.paper.quadruped.cartesian` states the form and why).
* **admittance** (position-based impedance, the paper's own architecture: Sec. 2.2, Fig. 1 and
  the "hierarchical separation between position control and impedance control" of Sec. 3.4).
  The measured ground force on the foot ``f`` drives a compliant offset ``d`` of the foot
  reference, ``m_d D^alpha d + b_d D d + k_d d = f - f_d`` (:class:`FOAdmittance`, solved
  implicitly at each sample; ``f_d`` the desired force of eq. 4, here the weight share of the
  stance feet), and the joint servos below track ``p_ref + d``.
* **direct** (force-based): ``F = -(m_d D^alpha e + b_d de/dt + k_d e)`` on the sampled foot
  error ``e = p_foot - p_ref``, ``tau = J^T F`` with MuJoCo's foot Jacobian (:class:`FOImpedance`).
  Sampled at 4 ms (zero-order hold), a point mass M under this law is stable only for
  M > 0.567 kg at alpha = 2 (spectral radius of the exact discrete loop) and M > ~0.139 kg at
  alpha = 1.7 (simulation, m_d = 1); the threshold grows with m_d.  The foot's operational inertia
  is 0.29-0.94 kg in the stance pose (MuJoCo, with Mini Cheetah's armature): the paper's m_d = 1
  stands at alpha = 1.7, m_d = 2 diverges.

For alpha = 2 the GL weights are (1, -2, 1): ``D^2`` is the backward second difference and the
realisations are the integer-order impedance ``m_d s^2 + b_d s + k_d``.

PD
--
The default (``pd_mode="cartesian"``) reads kp = 1e3, kd = 1e2 as the foot's stiffness (N/m) and
damping (N s/m), see :mod:`foanalysis.paper.quadruped.cartesian`.  ``pd_mode="servo"``: joint PD
``tau = kp (q_ref - q) + kd (qdot_ref - qdot)``, kp = 1e3 N m/rad, kd = 1e2 N m s/rad, with
``q_ref`` from the closed-form inverse kinematics of the foot references, realised as MuJoCo
position servos (kp, kv = kd, damping integrated implicitly, i.e. a motor-driver loop much faster
than the 4 ms controller) whose set points move on with the reference between control samples,
plus the feed-forward ``kd qdot_ref`` and ``J^T f_d`` on the torque motors.  Sampled at 4 ms
instead (``pd_mode="sampled"``), this joint PD is unstable: the knee's inertia is about
1.1e-2 kg m^2 with armature, so ``kd T / I ~ 38``, far above the explicit-damping limit 2.
"""
import numpy as np

from ...deprecation import renamed_kwargs
from ...errors import ParameterError, check_int, check_positive, check_range
from ..params import PAPER_SCENARIO, QUADRUPED_IMPEDANCE

__all__ = ["PD_KP", "PD_KD", "FO_PARAMS", "FOImpedance", "FOVelocityImpedance", "FOAdmittance", "sampled_pd_torque",
           "direct_fo_torques", "stance_torques"]

PD_KP = 1.0e3
PD_KD = 1.0e2
FO_PARAMS = {k: getattr(QUADRUPED_IMPEDANCE, k) for k in ("m_d", "b_d", "k_d", "alpha")}  # Sec. 4.2


def sampled_pd_torque(q, qd, q_ref, qd_ref, kp=PD_KP, kd=PD_KD):
    """Joint PD torque ``kp (q_ref - q) + kd (qd_ref - qd)``, vectorised over joints.

    Parameters
    ----------
    q, qd : ndarray
        Joint angles (rad) and rates (rad/s).
    q_ref, qd_ref : array_like
        Their references, same shape.
    kp, kd : float
        Gains (N m/rad, N m s/rad); default the paper's 1e3, 1e2.

    Returns
    -------
    ndarray
        Torques (N m), shape of ``q``.
    """
    return kp * (np.asarray(q_ref) - q) + kd * (np.asarray(qd_ref) - qd)


class _GLImpedance:
    """Shared state: validated parameters and the online GL kernel (:mod:`foanalysis.time.online`)."""

    @renamed_kwargs(h="dt")
    def __init__(self, m_d=FO_PARAMS["m_d"], b_d=FO_PARAMS["b_d"], k_d=FO_PARAMS["k_d"], alpha=FO_PARAMS["alpha"],
                 dt=PAPER_SCENARIO.dt, n_steps=2500, n_channels=8, memory=None, scheme="gl"):
        from ...time.weights import SCHEMES

        if scheme not in SCHEMES:
            raise ParameterError(f"scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}")
        self.scheme = scheme
        self.m_d = check_positive("m_d", m_d)
        self.b_d = check_positive("b_d", b_d, allow_zero=True)
        self.k_d = check_positive("k_d", k_d, allow_zero=True)
        self.alpha = check_range("alpha", alpha, 1.0, 2.0, hi_open=False, why="for the FO impedance")
        self.dt = check_positive("dt", dt)
        self.n_steps = check_int("n_steps", n_steps, lo=1)
        self.n_channels = check_int("n_channels", n_channels, lo=1)
        self.memory = None if memory is None else check_int("memory", memory, lo=2)
        # the GL window holds `memory` samples: the newest and memory - 1 past ones
        self._n_w = self.n_steps if self.memory is None else min(self.memory, self.n_steps)
        self._build_kernels()

    def _build_kernels(self):
        """The subclass's GL kernels (called once the parameters are validated)."""

    def _kernel(self, terms):
        from ...time.online import OnlineToeplitz
        from ...time.weights import system_sequence

        A = system_sequence(terms, self._n_w, self.dt, self.scheme)[0]
        return OnlineToeplitz(A, self.n_steps, channels=self.n_channels)

    def _vec(self, x):
        return np.asarray(x, dtype=float).reshape(self.n_channels)


class FOImpedance(_GLImpedance):
    """Direct FO impedance: force ``-(m_d D^alpha e + b_d edot + k_d e)`` from position errors.

    Parameters
    ----------
    m_d, b_d, k_d : float
        Desired mass (N s^alpha/m, > 0), damping (N s/m, >= 0), stiffness (N/m, >= 0).
        Paper Sec. 4.2: 1, 50, 1000 (:data:`foanalysis.paper.params.QUADRUPED_IMPEDANCE`).
    alpha : float
        Order in (1, 2]; 2 is the integer-order impedance.  Paper: 1.7 (printed "beta").
    dt : float
        Sample period (s), > 0; paper: 4 ms (``h``: deprecated keyword).
    n_steps : int
        Maximum number of samples (sizes the full-memory history), >= 1.
    n_channels : int
        Independent channels (4 feet x 2 axes = 8), >= 1.
    memory : int, optional
        Short-memory window (samples) of the GL sum, >= 2; None = full memory.
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}
        Weights of ``D^alpha`` (and of ``D`` in the admittance): Grunwald-Letnikov (eq. 1-2, first
        order, the paper's) or Lubich's BDF-p convolution quadrature of order 1-3, from the shared
        kernel :mod:`foanalysis.time.online`.

    Notes
    -----
    Call :meth:`force` once per sample, in order.  The GL sum costs O(n) per sample (one dot
    product over the stored history): at 4 ms and 10 s, 2500 samples, negligible next to the physics.
    """

    def _build_kernels(self):
        self._d_alpha = self._kernel([(1.0, self.alpha)])  # h^-alpha C^alpha: the GL derivative (eq. 1)

    def frac_derivative(self, e):
        """Push a sample and return ``D^alpha e`` at it (GL, eq. 1; or the chosen scheme).

        Parameters
        ----------
        e : array_like, shape (n_channels,)
            The newest sample.

        Returns
        -------
        ndarray, shape (n_channels,)
        """
        return self._d_alpha.apply(self._vec(e))

    def force(self, e, edot):
        """Commanded force ``-(m_d D^alpha e + b_d edot + k_d e)`` per channel (pushes ``e``).

        Parameters
        ----------
        e, edot : array_like, shape (n_channels,)
            Position error (m) and its rate (m/s).

        Returns
        -------
        ndarray, shape (n_channels,)
        """
        e, edot = self._vec(e), self._vec(edot)
        return -(self.m_d * self.frac_derivative(e) + self.b_d * edot + self.k_d * e)


class FOVelocityImpedance(_GLImpedance):
    """FO impedance from the measured velocity: ``F = -(m_d D^(alpha-1) edot + b_d edot + k_d e)``.

    ``D^(alpha-1) edot = D^alpha e`` for ``e = 0`` before the first sample (the GL weights compose
    exactly, ``w^(alpha) = w^(alpha-1) * w^(1)``); the default Cartesian form of the FO
    controller (:mod:`foanalysis.paper.quadruped.cartesian` says why).  Parameters are those of
    :class:`FOImpedance`.
    """

    def _build_kernels(self):
        self._d_rate = self._kernel([(1.0, self.alpha - 1.0)])
        # m_d h^(1-alpha) w^(alpha-1): the kernel of the term m_d D^(alpha-1) edot
        self.rate_kernel = self._kernel([(self.m_d, self.alpha - 1.0)])

    def force(self, e, edot):
        """Push the velocity sample and return ``-(m_d D^(alpha-1) edot + b_d edot + k_d e)``.

        Parameters
        ----------
        e, edot : array_like, shape (n_channels,)
            Position error (m) and its rate (m/s), measured.

        Returns
        -------
        ndarray, shape (n_channels,)
        """
        e, edot = self._vec(e), self._vec(edot)
        return -(self.m_d * self._d_rate.apply(edot) + self.b_d * edot + self.k_d * e)


class FOAdmittance(_GLImpedance):
    """FO admittance: offset ``d`` with ``m_d D^alpha d + b_d D d + k_d d = f`` (position-based).

    Parameters are those of :class:`FOImpedance` (``scheme`` included).  Each call of :meth:`displacement` solves the
    implicit GL / backward-difference equation for the new sample:

        (m_d h^-alpha + b_d / h + k_d) d_n = f_n - m_d h^-alpha sum_{i>=1} C_i d_{n-i} + (b_d / h) d_{n-1},

    which is the exact backward-difference (GL with ``C = 1, -2, 1``) scheme of
    ``m_d s^2 + b_d s + k_d`` at alpha = 2.
    """

    def _build_kernels(self):
        # m_d h^-alpha C^alpha + b_d h^-1 (1, -1) + k_d: the implicit GL / backward-difference law
        self._law = self._kernel([(self.m_d, self.alpha), (self.b_d, 1.0), (self.k_d, 0.0)])

    def displacement(self, f):
        """Push a force sample and return the new offset ``d_n`` per channel.

        Parameters
        ----------
        f : array_like, shape (n_channels,)
            Force error ``f - f_d`` (N).

        Returns
        -------
        ndarray, shape (n_channels,)
            Offsets (m).
        """
        return self._law.solve(self._vec(f))


# The two classes built on FOImpedance's parameters document them once, there (python -OO
# strips docstrings: nothing to share then).
if FOImpedance.__doc__:
    _SHARED_PARAMETERS = FOImpedance.__doc__[FOImpedance.__doc__.index("    Parameters\n"):
                                             FOImpedance.__doc__.index("    Notes\n")]
    for _cls in (FOVelocityImpedance, FOAdmittance):
        _cls.__doc__ = _cls.__doc__.rstrip() + "\n\n" + _SHARED_PARAMETERS


def stance_torques(model, data, idx, f_d, jac):
    """Joint torques ``J^T (0, 0, -f_d)`` that make each foot push on the ground with ``f_d``.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The model and its state (kinematics of the last step are used: a 1 ms lag).
    idx : LegIndex
        Name lookups of :func:`~foanalysis.paper.quadruped.model.leg_index`.
    f_d : ndarray, shape (4,)
        Desired vertical ground force per foot (N), >= 0.
    jac : ndarray, shape (3, nv)
        Scratch space for ``mj_jacSite``.

    Returns
    -------
    ndarray, shape (4, 2)
        (hip, knee) torque per leg (N m).
    """
    import mujoco

    tau = np.empty((4, 2))
    for j in range(4):  # four feet: per-foot MuJoCo Jacobian call
        mujoco.mj_jacSite(model, data, jac, None, idx.foot_site[j])
        tau[j] = -f_d[j] * jac[2, idx.dof[j]]  # pushing the foot down: the ground pushes back up
    return tau


def direct_fo_torques(model, data, idx, imp, p_ref, v_ref, jac):
    """FO impedance at the four feet -> joint torques ``tau = J^T F`` (world frame, MuJoCo Jacobian).

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The model and its current state (kinematics recomputed here).
    idx : LegIndex
        Name lookups of :func:`~foanalysis.paper.quadruped.model.leg_index`.
    imp : FOImpedance
        The law (8 channels: 4 feet x (x, z)); one sample is pushed per call.
    p_ref, v_ref : ndarray, shape (4, 2)
        Foot references (m, m/s), hip frame.
    jac : ndarray, shape (3, nv)
        Scratch space for ``mj_jacSite``.

    Returns
    -------
    ndarray, shape (4, 2)
        (hip, knee) torque per leg (N m).
    """
    import mujoco

    # positions/Jacobians at the current state (mj_step leaves kinematics one step old)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    R = data.xmat[idx.trunk_body].reshape(3, 3)
    hips = data.xpos[idx.trunk_body] + idx.hip_offset @ R.T  # hip positions, world frame
    e = np.empty((4, 2))
    edot = np.empty((4, 2))
    jacs = np.empty((4, 3, 2))
    qd = data.qvel[idx.dof]
    for j in range(4):  # four feet: per-foot MuJoCo Jacobian call
        mujoco.mj_jacSite(model, data, jac, None, idx.foot_site[j])
        jacs[j] = jac[:, idx.dof[j]]
    rel_w = data.site_xpos[idx.foot_site] - hips  # foot relative to hip, world frame
    rel_b = rel_w @ R  # = R^T rel_w per row: hip frame
    vel_b = np.einsum("lij,lj->li", jacs, qd) @ R  # relative velocity from the leg joints only
    e[:] = rel_b[:, [0, 2]] - p_ref
    edot[:] = vel_b[:, [0, 2]] - v_ref
    F_b = imp.force(e.ravel(), edot.ravel()).reshape(4, 2)
    F_w = np.stack((F_b[:, 0], np.zeros(4), F_b[:, 1]), axis=1) @ R.T  # R F_b per row
    return np.einsum("lij,li->lj", jacs, F_w)
