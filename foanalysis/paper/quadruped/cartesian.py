"""Cartesian leg impedance at the feet, the default form of both controllers (issue 16 item 3).

Form and why
------------
Both controllers are impedances of the foot about its gait reference, in the hip frame (x, z):

* the paper's PD read at the foot: ``F = -(k_p e + k_d de/dt)``, ``k_p = 1e3`` N/m,
  ``k_d = 1e2`` N s/m (Sec. 4.2);
* the FO impedance: ``F = -(m_d D^alpha e + b_d de/dt + k_d e)``, ``m_d = 1``, ``b_d = 50``,
  ``k_d = 1000``, ``alpha = 1.7`` (eq. 6 with the stiffness of eq. 3, rho = 0).

Read this way the two controllers share their stiffness (``k_p = k_d = 1000`` N/m, the units of
the FO parameters) and differ only in their dynamic terms, which is the comparison the paper draws.
The gains read as joint gains (1e3 N m/rad, 1e2 N m s/rad on 0.2 m segments) make the foot a
~2500 N s/m damper that turns any touch-down speed into an impact and the stance legs chatter
(kept as ``pd_mode="servo"`` / ``fo_form="admittance"`` in :func:`~.run.run_quadruped`).  A
position-based admittance needs such a stiff inner loop and acts only after the force is measured,
later than the few milliseconds an impact lasts; so the impedance is applied at the foot directly.

Realisation: a fast impedance loop and the 4 ms controller
----------------------------------------------------------
Each foot has two MuJoCo actuators with a site transmission from the hip site to the foot site
(``quadruped.xml``): force ``ctrl - k L - b dL/dt`` along x and z of the trunk frame, with ``L``
the foot position relative to the hip.  MuJoCo integrates this instantaneous part implicitly at
every 1 ms physics step, like a motor driver's current loop; the controller, sampled at the
paper's 4 ms, sets ``ctrl``.  For PD, ``k = k_p``, ``b = k_d`` and ``ctrl = k_p p_ref + k_d v_ref``
(plus the feed-forward below).  For the FO impedance, ``D^alpha e = D^(alpha-1) de/dt`` (the GL
weights compose exactly, ``w^(alpha) = w^(alpha-1) * w^(1)``, with ``e = 0`` before the release),
and the sampled operator ``m_d h^(1-alpha) sum_i w_i de/dt_{n-i}`` is split into its newest term,
a damping ``m_d h^(1-alpha) w_0`` (47.6 N s/m at h = 4 ms) added to ``b = b_d`` in the actuator,
and its memory ``sum_{i>=1}``, computed on the shared online kernel :mod:`foanalysis.time.online` from
the velocities measured at the control samples and held over the period.  (The direct form
``m_d D^alpha e`` on sampled positions diverges with ``m_d = 1`` at 4 ms; see
:mod:`.controllers`.)  At ``alpha = 2`` the split is ``m_d (de/dt(t) - de/dt_n) / h``, a sampled
acceleration.

Shared by both (so that the comparison is of the impedance laws alone)
--------------------------------------------------------------------
* the legs' gravity and Coriolis torques (``qfrc_bias``) and, in swing, the inertia torques of
  the reference foot acceleration (``M_leg J^-1 a_ref``) on the joint motors: the swing feet
  track their Bezier references (:mod:`.gait`) and land softly;
* the stance force feed-forward ``f_d`` (the desired force of eq. 4): the weight shared smoothly
  by the stance feet (:meth:`.gait.TrotGait.load_share`) that touch the ground (measured over the
  last period; pushed onto a foot in the air it would drive the foot into the ground), plus a
  virtual-model correction that holds trunk height and pitch (and roll in the 3d model)
  (:data:`POSTURE_GAINS`), distributed by the same shares.

The 3d model (hip ab/ad joints)
-------------------------------
The same impedance acts along the third, lateral axis: a ``{leg}_y_imp`` actuator per foot holds
the foot under its hip (y = 0 in the hip frame), and MuJoCo's site transmission applies it through
the 3x3 leg Jacobian (ab/ad, hip, knee), for PD and FO alike (12 FO memory channels).  A stiff
ab/ad servo would hold the feet under the hips as well, but it would be a third law beside the
two under test, and a joint stiffness, not a foot one.  The stance forces correct height, pitch
and roll at once by a share-weighted least-squares distribution over the measured feet
(:meth:`CartesianLegControl.stance_forces`).  With one diagonal pair down, no foot force has a
moment about the line through the two feet, and the heavy swing legs (1 kg of the 6 kg each)
tip the trunk about it; so the swing feet land on the ground under the tilted trunk, at zero
ground-relative velocity, and sideways on the roll rate and angle (:data:`ROLL_PLACEMENT`,
:data:`ROLL_ANGLE_PLACEMENT`; :meth:`CartesianLegControl.ground_reference`), the same for both
controllers.
"""
import numpy as np

__all__ = ["POSTURE_GAINS", "ROLL_PLACEMENT", "ROLL_ANGLE_PLACEMENT", "CartesianLegControl"]

# trunk height (N/m, N s/m) and pitch (N m/rad, N m s/rad) gains of the virtual-model stance
# correction: on the 6 kg robot ~18 rad/s and a damping ratio ~0.7 in height
_MU = 1e-4  # m^2: damping of the 3d force distribution (moment arms under 1 cm are not used)
# lateral foot placement on the roll rate and angle (ours): a landing foot moves sideways by
# ROLL_PLACEMENT * omega_x + ROLL_ANGLE_PLACEMENT * roll (m).  In two-leg support the swing legs' forward
# swing tips the trunk about the support diagonal, roll alternating in sign from one pair to the next;
# placed this way the next support line leaves the centre of mass on the side where gravity tips the
# trunk against the roll the next swing will cause.  Chosen by scans of 10 s walks: the rate gain alone
# holds both controllers' roll within 0.1 rad for 0.022-0.03 m s/rad (PD leaves it at 0.02 and 0.035,
# and on a stiffer contact, solref 0.004 s); the angle term (0.05-0.1 m/rad) keeps PD there on solref
# 0.004-0.02 s as well
ROLL_PLACEMENT = 0.025
ROLL_ANGLE_PLACEMENT = 0.1
POSTURE_GAINS = {"k_z": 2000.0, "d_z": 150.0, "k_pitch": 300.0, "d_pitch": 20.0, "k_roll": 100.0, "d_roll": 8.0}


def _cross(w, r):
    # w x r for one vector w and rows r (np.cross costs ten times more on these small arrays)
    out = np.empty(r.shape)
    out[:, 0] = w[1] * r[:, 2] - w[2] * r[:, 1]
    out[:, 1] = w[2] * r[:, 0] - w[0] * r[:, 2]
    out[:, 2] = w[0] * r[:, 1] - w[1] * r[:, 0]
    return out


def _full_inertia(model, data, out):
    import mujoco

    try:
        mujoco.mj_fullM(model, data, out)  # MuJoCo >= 4
    except TypeError:
        mujoco.mj_fullM(model, out, data.qM)  # MuJoCo 3


class CartesianLegControl:
    """The 4 ms controller of the Cartesian foot impedance (PD or FO) and its feed-forward.

    Parameters
    ----------
    model : mujoco.MjModel
        The quadruped; the foot actuators' ``k, b`` are set here (servos must be off).
    idx : LegIndex
        Name lookups of :func:`~foanalysis.paper.quadruped.model.leg_index`.
    k, b : float
        Stiffness (N/m) and instantaneous damping (N s/m) of the foot actuators.
    memory : OnlineToeplitz or None
        FO memory kernel over the 8 velocity-error channels (``A_i`` for i >= 1 used), None for PD.
    z_des : float
        Trunk-centre height to hold (m).
    weight : float
        Robot weight (N).
    posture : dict, optional
        Overrides of :data:`POSTURE_GAINS`.

    Attributes
    ----------
    axes, motors : ndarray, shape (4, n_axes)
        Ids of the foot actuators (:attr:`LegIndex.foot_axes`) and of the joint motors
        (:attr:`LegIndex.leg_motors`) the commands of :meth:`update` go to.
    n_axes : int
        2 in the planar model (x, z), 3 in the 3d model (x, z, y).
    """

    def __init__(self, model, idx, k, b, memory, z_des, weight, posture=None):
        from .model import set_foot_impedance

        set_foot_impedance(model, k, b)
        self.model, self.idx, self.k, self.b, self.memory = model, idx, float(k), float(b), memory
        self.z_des, self.weight = float(z_des), float(weight)
        self.g = dict(POSTURE_GAINS, **(posture or {}))
        self._jac = np.zeros((3, model.nv))
        self._M = np.zeros((model.nv, model.nv))
        self._hip_x = idx.hip_offset[:, 0]
        self._dofs = idx.leg_dofs  # (hip, knee[, abad]) per leg
        self.axes, self.motors = idx.foot_axes, idx.leg_motors  # actuator ids, looked up once
        self.n_axes = self._dofs.shape[1]  # 2 planar (x, z), 3 in 3d (x, z, y)
        self._rows = [0, 2, 1][: self.n_axes]  # the trunk-frame rows of those axes
        self._blocks = [np.ix_(d, d) for d in self._dofs]  # each leg's block of the inertia matrix

    def pad(self, ref):
        """Foot references ``(x, z)`` extended by the lateral axis of the 3d model (the foot under
        the hip: ``y = 0``).

        Parameters
        ----------
        ref : ndarray, shape (..., 4, 2)
            Positions, velocities or accelerations ``(x, z)`` per leg, hip frame.

        Returns
        -------
        ndarray, shape (..., 4, n_axes)
            ``ref`` itself in the planar model, ``(x, z, 0)`` per leg in the 3d model.
        """
        if self.n_axes == 2:
            return ref
        out = np.zeros(ref.shape[:-1] + (3,))
        out[..., :2] = ref
        return out

    def ground_reference(self, data, p_ref, v_ref, land, stand_height):
        """3d model: swing references that land on the ground actually under the hip.

        The gait's references assume a level trunk at its nominal height moving straight on; the
        MIT Cheetah swing curve is a ground-frame one.  So towards touch-down (weight ``land``,
        :meth:`~foanalysis.paper.quadruped.gait.TrotGait.landing_blend`) the reference is taken in the
        level heading frame (yaw removed), its height moved to the ground under the measured hip,
        and expressed in the tilted trunk frame; its velocity loses the hip's vertical velocity and
        the trunk's rotation (``-omega x p``), so the foot meets the ground at the Bezier's zero
        ground-relative velocity whatever the trunk's roll and pitch; and it lands
        :data:`ROLL_PLACEMENT` ``* omega_x +`` :data:`ROLL_ANGLE_PLACEMENT` ``* roll`` to the side
        (lateral balance by foot placement: no foot force has a moment about the line through two
        diagonal stance feet).

        Parameters
        ----------
        data : mujoco.MjData
            The current state.
        p_ref, v_ref : ndarray, shape (4, 2)
            The gait's ``(x, z)`` references (m, m/s), hip frame.
        land : ndarray, shape (4,)
            Weights in [0, 1]: 0 in stance and at lift-off, 1 at touch-down.
        stand_height : float
            The gait's hip-to-foot-centre distance (m).

        Returns
        -------
        p, v : ndarray, shape (4, 3)
            ``(x, z, y)`` references in the trunk frame.
        """
        from .model import DIMS

        idx = self.idx
        R = data.xmat[idx.trunk_body].reshape(3, 3)
        v0 = idx.trunk_dof[0]
        w_loc = data.qvel[v0 + 3:v0 + 6]  # free joint: angular velocity in the trunk frame
        hip_z = data.xpos[idx.trunk_body, 2] + idx.hip_offset @ R[2]
        hip_zdot = data.qvel[v0 + 2] + _cross(w_loc, idx.hip_offset) @ R[2]
        lev = self.pad(p_ref)[:, [0, 2, 1]]  # (x, y, z) in the level heading frame
        vlev = self.pad(v_ref)[:, [0, 2, 1]]
        lev[:, 2] += land * (stand_height - (hip_z - DIMS.foot_radius))
        lev[:, 1] += land * (ROLL_PLACEMENT * w_loc[0] + ROLL_ANGLE_PLACEMENT * np.arctan2(R[2, 1], R[2, 2]))
        vlev[:, 2] -= land * hip_zdot
        c, s = R[0, 0], R[1, 0]
        n = np.hypot(c, s)
        tilt = np.array([[c / n, s / n, 0.0], [-s / n, c / n, 0.0], [0.0, 0.0, 1.0]]) @ R  # heading -> trunk
        p = lev @ tilt
        v = vlev @ tilt - _cross(w_loc, p)
        lw = land[:, None]
        p = lev + lw * (p - lev)
        v = vlev + lw * (v - vlev)
        return p[:, [0, 2, 1]], v[:, [0, 2, 1]]

    def foot_state(self, data):
        """Foot positions and velocities relative to the hips, hip frame.

        Parameters
        ----------
        data : mujoco.MjData
            The current state (``actuator_length``/``actuator_velocity`` of the foot actuators,
            from the last step).

        Returns
        -------
        p, v : ndarray, shape (4, n_axes)
            ``(x, z)`` per leg (3d: ``(x, z, y)``) (m) and their rates (m/s).
        """
        ids = self.axes
        return data.actuator_length[ids], data.actuator_velocity[ids]

    def stance_forces(self, data, share):
        """Desired vertical ground force per foot (N): weight share plus posture correction.

        Parameters
        ----------
        data : mujoco.MjData
            The current state (trunk height, pitch and their rates, by name).
        share : ndarray, shape (4,)
            Load shares (sum 1), from :meth:`~foanalysis.paper.quadruped.gait.TrotGait.load_share`.

        Returns
        -------
        ndarray, shape (4,)
            ``f_d >= 0`` per foot.
        """
        from .model import trunk_state

        g, idx = self.g, self.idx
        _, z, pitch, roll, zdot, pitch_rate = trunk_state(self.model, data, idx)
        f_z = g["k_z"] * (self.z_des - z) - g["d_z"] * zdot
        # a positive pitch is nose down; vertical forces f_i at x_i give the moment -sum f_i x_i about +y
        m_y = -g["k_pitch"] * pitch - g["d_pitch"] * pitch_rate
        if idx.kind == "planar":
            x = self._hip_x
            f = (self.weight + f_z) * share - m_y * share * x / max(float(np.sum(share * x * x)), 1e-12)
            return np.maximum(f, 0.0)
        # 3d: height, pitch and roll (about +x, positive: left side up) at once, by the share-weighted
        # least-squares distribution over the measured stance feet (x_i, y_i from the trunk centre):
        # f = S A^T (A S A^T + mu I)^-1 b, A = (1, x_i, y_i), b = (W + f_z, -m_y, m_x).  With one
        # diagonal pair down the moment about the diagonal cannot be made by any foot force (the
        # feet are on that line); the damped inverse then asks only for the part that can be made
        wx = data.qvel[idx.trunk_dof[2] - 1]  # angular rate about the trunk's x axis (free joint, local)
        m_x = -g["k_roll"] * roll - g["d_roll"] * wx
        p, _ = self.foot_state(data)
        A = np.vstack((np.ones(4), idx.hip_offset[:, 0] + p[:, 0], idx.hip_offset[:, 1] + p[:, 2]))
        AS = A * share
        lam = np.linalg.solve(AS @ A.T + _MU * np.eye(3), [self.weight + f_z, -m_y, m_x])
        return np.maximum(AS.T @ lam, 0.0)

    def update(self, data, p_ref, v_ref, a_ref, share, swing):
        """Compute this sample's actuator commands.

        Parameters
        ----------
        data : mujoco.MjData
            The current state.
        p_ref, v_ref, a_ref : ndarray, shape (4, n_axes)
            Foot reference position (m), velocity (m/s) and acceleration (m/s^2), hip frame
            (``(x, z)``; 3d ``(x, z, y)``, see :meth:`pad`).
        share : ndarray, shape (4,)
            Load shares of the stance force feed-forward.
        swing : ndarray of bool, shape (4,)
            Legs whose reference is in swing (inertia feed-forward).

        Returns
        -------
        ctrl_foot : ndarray, shape (4, n_axes)
            Commands of the foot actuators (N) at the sample instant (:attr:`LegIndex.foot_axes`).
        tau : ndarray, shape (4, n_axes)
            Joint motor torques (N m) on (hip, knee[, abad]): gravity/Coriolis and swing inertia
            feed-forward.
        f_d : ndarray, shape (4,)
            The stance force feed-forward (N).
        """
        import mujoco

        m, idx = self.model, self.idx
        p, v = self.foot_state(data)
        ctrl = self.k * p_ref + self.b * v_ref
        if self.memory is not None:
            # push the newest velocity error; the memory sum_{i>=1} A_i edot_{n+1-i} then holds
            # for the coming period, while A_0 edot(t) acts inside the actuator
            self.memory.apply((v - v_ref).ravel())
            ctrl = ctrl - self.memory.past().reshape(4, self.n_axes)
        f_d = self.stance_forces(data, share)
        ctrl[:, 1] -= f_d  # push the foot down: the ground pushes back up with f_d
        tau = data.qfrc_bias[self._dofs].copy()
        if np.any(swing):
            mujoco.mj_kinematics(m, data)
            mujoco.mj_comPos(m, data)
            _full_inertia(m, data, self._M)
            R = data.xmat[idx.trunk_body].reshape(3, 3)
            for j in np.nonzero(swing)[0]:  # at most four legs
                mujoco.mj_jacSite(m, data, self._jac, None, idx.foot_site[j])
                J = (R.T @ self._jac[:, self._dofs[j]])[self._rows]
                tau[j] += self._M[self._blocks[j]] @ np.linalg.solve(J, a_ref[j])
        return ctrl, tau, f_d
