"""Foot contact forces from MuJoCo's contact data (``data.contact`` + ``mj_contactForce``).

``mj_contactForce`` returns the force in the contact frame (normal first); the frame's rows are
the normal (pointing from geom1 to geom2) and the two tangents, and the force is the one geom1
exerts on geom2.  So the force on the foot in world coordinates is ``+frame.T @ f`` when the foot
is geom2 and ``-frame.T @ f`` when it is geom1.  The test compares the per-foot sums with
MuJoCo's own per-body totals ``cfrc_ext`` and with the weight of a standing robot.
"""
import numpy as np

__all__ = ["foot_forces"]


def foot_forces(model, data, foot_geoms, trunk_geom, out=None, buf=None):
    """World-frame contact force on each foot, summed over its contacts.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
    foot_geoms : ndarray of int, shape (n_feet,)
    trunk_geom : int
        Geom whose contact with anything flags a fall.
    out : ndarray, shape (n_feet, 3), optional
        Filled in place (zeroed first).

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
    trunk_contact = False
    for i in range(data.ncon):
        c = data.contact[i]
        g1, g2 = c.geom1, c.geom2
        if g1 == trunk_geom or g2 == trunk_geom:
            trunk_contact = True
            continue
        hit2 = np.nonzero(foot_geoms == g2)[0]
        hit1 = np.nonzero(foot_geoms == g1)[0]
        if hit1.size == 0 and hit2.size == 0:
            continue
        mujoco.mj_contactForce(model, data, i, f6)
        fw = c.frame.reshape(3, 3).T @ f6[:3]
        if hit2.size:
            forces[hit2[0]] += fw
        if hit1.size:
            forces[hit1[0]] -= fw
    return forces, trunk_contact
