"""Foot contact forces from MuJoCo's contact data (``data.contact`` + ``mj_contactForce``).

``mj_contactForce`` returns the force in the contact frame (normal first); the frame's rows are
the normal (pointing from geom1 to geom2) and the two tangents, and the force is the one geom1
exerts on geom2.  So the force on the foot in world coordinates is ``+frame.T @ f`` when the foot
is geom2 and ``-frame.T @ f`` when it is geom1.  The test compares the per-foot sums with
MuJoCo's own per-body totals ``cfrc_ext`` and with the weight of a standing robot.
"""
import numpy as np

__all__ = ["foot_forces", "foot_lookup", "fall_reason", "FALL_HEIGHT", "FALL_PITCH", "FALL_ROLL"]

FALL_HEIGHT = 0.12  # trunk centre below this height (m) = fallen
FALL_PITCH = 1.0  # |pitch| above this (rad) = fallen
FALL_ROLL = 1.0  # |roll| above this (rad) = fallen (3d model)


def foot_lookup(model, foot_geoms):
    """Array ``geom id -> foot index`` (-1 for geoms that are not feet), for :func:`foot_forces`.

    Parameters
    ----------
    model : mujoco.MjModel
        The quadruped.
    foot_geoms : sequence of int
        Foot geom ids, in ``LEGS`` order.

    Returns
    -------
    ndarray of int, shape (ngeom,)
    """
    lut = np.full(model.ngeom, -1, dtype=int)
    lut[np.asarray(foot_geoms)] = np.arange(len(foot_geoms))
    return lut


def foot_forces(model, data, foot_geoms, trunk_geom, out=None, buf=None, lut=None):
    """World-frame contact force on each foot, summed over its contacts.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    foot_geoms : ndarray of int, shape (n_feet,)
    trunk_geom : int
        Geom whose contact with anything flags a fall.
    out : ndarray, shape (n_feet, 3), optional
        Filled in place (zeroed first).
    buf : ndarray, shape (6,), optional
        Scratch space for ``mj_contactForce``.
    lut : ndarray, optional
        ``foot_lookup(model, foot_geoms)``, to avoid rebuilding it every call.

    Returns
    -------
    forces : ndarray, shape (n_feet, 3)
        Force the ground exerts on each foot (N), world frame.
    trunk_contact : bool
    """
    import mujoco

    forces = np.zeros((len(foot_geoms), 3)) if out is None else out
    forces[:] = 0.0
    f6 = np.zeros(6) if buf is None else buf
    lut = foot_lookup(model, foot_geoms) if lut is None else lut
    ncon = data.ncon
    if ncon == 0:
        return forces, False
    geoms = data.contact.geom[:ncon]
    trunk_contact = bool(np.any(geoms == trunk_geom))
    frames = data.contact.frame[:ncon]
    feet = lut[geoms]  # (ncon, 2): foot index of geom1, geom2 or -1
    for i in np.nonzero((feet >= 0).any(axis=1))[0]:  # a few contacts per step
        mujoco.mj_contactForce(model, data, i, f6)
        fw = frames[i].reshape(3, 3).T @ f6[:3]
        if feet[i, 1] >= 0:
            forces[feet[i, 1]] += fw
        if feet[i, 0] >= 0:
            forces[feet[i, 0]] -= fw
    return forces, trunk_contact


def fall_reason(model, data, idx, trunk_state):
    """Why the robot counts as fallen (a short text), or None: MuJoCo instability, trunk below
    FALL_HEIGHT, |pitch| above FALL_PITCH, or a trunk contact.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The model and its current state.
    idx : LegIndex
        Name lookups (the trunk geom).
    trunk_state : sequence of float
        Trunk ``(x, z, pitch)`` or ``(x, z, pitch, roll)`` (m, m, rad, rad).

    Returns
    -------
    str or None
    """
    import mujoco

    if not np.all(np.isfinite(data.qacc)) or data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0:
        return "simulation unstable (MuJoCo bad qacc)"
    if trunk_state[1] < FALL_HEIGHT:
        return f"trunk below {FALL_HEIGHT} m"
    if abs(trunk_state[2]) > FALL_PITCH:
        return f"|pitch| above {FALL_PITCH} rad"
    if len(trunk_state) > 3 and abs(trunk_state[3]) > FALL_ROLL:
        return f"|roll| above {FALL_ROLL} rad"
    if data.ncon and np.any(data.contact.geom[: data.ncon] == idx.trunk_geom):
        return "trunk touched the ground"
    return None
