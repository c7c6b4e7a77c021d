"""The MuJoCo quadruped of Sec. 4.2: loading, stated dimensions and masses, leg kinematics.

Conventions
-----------
* World frame: x forward, y left, z up.  Legs are ordered ``FL, FR, RL, RR`` everywhere.
* Hip and knee hinges turn about +y; a positive angle swings the distal segment backward (-x).
  At zero angles the leg points straight down.  Knees bend backward (knee angle < 0, knee behind
  the hip), the "knees-back" configuration of e.g. MIT Mini Cheetah.
* Foot position = centre of the spherical foot, expressed in the hip frame (the trunk frame
  translated to the hip): ``(x, z)``; the foot is under the hip at ``(0, -h)``.
"""
from dataclasses import dataclass, asdict
from importlib import resources

import numpy as np

from ...errors import ParameterError, check_positive, check_range

__all__ = [
    "LEGS",
    "QuadrupedDims",
    "DIMS",
    "MODEL_FILE",
    "load_model",
    "set_servo_gains",
    "set_foot_impedance",
    "trunk_state",
    "set_trunk_height",
    "MODELS",
    "LegIndex",
    "leg_index",
    "leg_ik",
    "leg_fk",
]

LEGS = ("FL", "FR", "RL", "RR")
MODELS = ("planar", "3d")  # sagittal-plane trunk (x, z, pitch), or a free floating base with hip ab/ad joints
_PLANAR_ROOT = ('<joint name="rootx" type="slide" axis="1 0 0"/>\n      <joint name="rootz" type="slide" axis="0 0 1"/>\n'
                '      <joint name="rooty" type="hinge" axis="0 1 0"/>')
MODEL_FILE = "quadruped.xml"


@dataclass(frozen=True)
class QuadrupedDims:
    """Dimensions and masses of ``quadruped.xml`` (SI units).

    The paper gives only the masses (``m_body = 2 kg``, ``m_uleg = m_lleg = 0.5 kg``, Sec. 4.2);
    segment lengths, hip positions, trunk size and armature are MIT Mini Cheetah's (Katz et al.,
    ICRA 2019; ``MiniCheetah.h`` of the open-source Cheetah-Software), the foot radius and the
    nominal stance are ours; ``quadruped.xml`` lists each value and its source.

    Parameters
    ----------
    m_body, m_uleg, m_lleg : float
        Trunk, upper-leg and lower-leg masses (kg); paper: 2, 0.5, 0.5.
    l_upper, l_lower : float
        Segment lengths hip-knee and knee-foot centre (m); Mini Cheetah: 0.209, 0.175.
    foot_radius : float
        Spherical foot radius (m); ours: 0.02.
    trunk_size : tuple of float
        Trunk box (length, width, height) (m).
    hip_x, hip_y : float
        Hip positions in the trunk frame, +- (m); Mini Cheetah: 0.19, 0.111.
    stand_height : float
        Hip-to-foot-centre distance of the nominal stance (m).
    """

    m_body: float = 2.0
    m_uleg: float = 0.5
    m_lleg: float = 0.5
    l_upper: float = 0.209
    l_lower: float = 0.175
    foot_radius: float = 0.02
    trunk_size: tuple = (0.4, 0.098, 0.1)
    hip_x: float = 0.19
    hip_y: float = 0.111
    stand_height: float = 0.30  # hip-to-foot-centre distance of the nominal stance (m)

    @property
    def total_mass(self):
        """Robot mass (kg): trunk and eight segments."""
        return self.m_body + 4 * (self.m_uleg + self.m_lleg)

    def as_dict(self):
        """The fields and ``total_mass`` as a JSON-ready dict."""
        d = asdict(self)
        d["total_mass"] = self.total_mass
        return d


DIMS = QuadrupedDims()


def _apply_contact(model, solref, solimp):
    # Every geom gets the same solref/solimp, so MuJoCo's mixing of the two geoms of a contact
    # (solmix) returns exactly these values.
    model.geom_solref[:] = np.asarray(solref, dtype=float)
    model.geom_solimp[:] = np.asarray(solimp, dtype=float)


def load_model(servos=True, solref=(0.005, 1.0), solimp=(0.9, 0.95, 0.001, 0.5, 2.0), timestep=0.001,
               kind="planar"):
    """Compile ``quadruped.xml`` and prepare it for one controller.

    Parameters
    ----------
    servos : bool
        True keeps the joint position servos (kp = 1e3, kv = 1e2, the continuous joint PD);
        False zeroes them so that only the torque motors act (FO impedance through
        ``tau = J^T F``, or a PD sampled at the control period).
    solref : (float, float)
        MuJoCo contact ``(timeconst, dampratio)``; timeconst must be >= 2 * timestep (below
        that MuJoCo silently clamps it).  Default (0.005, 1): a hard floor, 5 physics steps.
    solimp : sequence of 5 floats
        MuJoCo impedance ``(dmin, dmax, width, midpoint, power)``; MuJoCo's default.
    timestep : float
        Physics step (s), in (0, 0.002]; default 1 ms (control runs every 4 ms).
    kind : {"planar", "3d"}
        ``"planar"``: the trunk moves in the sagittal plane only (x, z, pitch joints ``rootx``,
        ``rootz``, ``rooty``); ``"3d"``: a free floating base (joint ``root``: roll, yaw and lateral
        motion allowed) and a hip ab/ad joint per leg (``{leg}_abad``, about the trunk's x, Mini
        Cheetah's offset and armature, see ``quadruped.xml``) with its motor, servo and a lateral
        foot actuator ``{leg}_y_imp``.

    Returns
    -------
    model : mujoco.MjModel

    Raises
    ------
    ParameterError
        On out-of-range contact/time settings.
    """
    import mujoco

    timestep = check_range("timestep", timestep, 0.0, 0.002, hi_open=False)
    solref = tuple(solref)
    if len(solref) != 2:
        raise ParameterError(f"solref must have 2 values (timeconst, dampratio), got {solref!r}")
    tc = check_positive("solref timeconst", solref[0])
    check_positive("solref dampratio", solref[1])
    if tc < 2 * timestep:
        raise ParameterError(
            f"solref timeconst must be in [{2 * timestep:g}, inf) (2 x timestep), got {tc:g}")
    solimp = tuple(solimp)
    if len(solimp) != 5:
        raise ParameterError(f"solimp must have 5 values, got {solimp!r}")
    check_range("solimp dmin", solimp[0], 0.0, 1.0)
    check_range("solimp dmax", solimp[1], 0.0, 1.0)
    if kind not in MODELS:
        raise ParameterError(f"model kind must be one of {', '.join(map(repr, MODELS))}, got {kind!r}")
    xml = resources.files("foanalysis.paper.quadruped").joinpath(MODEL_FILE).read_text()
    if kind == "3d":
        if _PLANAR_ROOT not in xml:
            raise ParameterError("quadruped.xml has no planar root joints to replace")  # a packaging bug
        xml = _with_abad(xml.replace(_PLANAR_ROOT, '<freejoint name="root"/>'))
    model = mujoco.MjModel.from_xml_string(xml)
    model.opt.timestep = timestep
    _apply_contact(model, solref, solimp)
    if not servos:
        set_servo_gains(model, 0.0, 0.0)
    return model


def _with_abad(xml):
    # the 3d legs: each upper leg hangs from an ab/ad body (hinge about the trunk's x) whose values
    # come from quadruped.xml (the "abad" default class, the "abad_offset" numeric, the sources there)
    import xml.etree.ElementTree as ET

    root = ET.fromstring(xml)
    off = float(root.find(".//custom/numeric[@name='abad_offset']").get("data"))
    trunk = root.find(".//body[@name='trunk']")
    act = root.find("actuator")
    for leg in LEGS:
        upper = trunk.find(f"body[@name='{leg}_upper']")
        x, y, z = (float(v) for v in upper.get("pos").split())
        s = float(np.sign(y))
        abad = ET.Element("body", name=f"{leg}_abad", pos=f"{x:g} {y - s * off:g} {z:g}")
        ET.SubElement(abad, "joint", {"name": f"{leg}_abad", "class": "abad"})
        ET.SubElement(abad, "inertial", pos="0 0 0", mass="1e-6", diaginertia="1e-9 1e-9 1e-9")
        trunk.insert(list(trunk).index(upper), abad)
        trunk.remove(upper)
        upper.set("pos", f"0 {s * off:g} 0")
        abad.append(upper)
        ET.SubElement(act, "motor", name=f"{leg}_abad_tau", joint=f"{leg}_abad")
        ET.SubElement(act, "position", name=f"{leg}_abad_pd", joint=f"{leg}_abad", kp="1000", kv="100")
        ET.SubElement(act, "general", name=f"{leg}_y_imp", site=f"{leg}_foot", refsite=f"{leg}_hip",
                      gear="0 1 0 0 0 0", biastype="affine", gainprm="1", biasprm="0 0 0")
    return ET.tostring(root, encoding="unicode")


def set_foot_impedance(model, k, b):
    """Set stiffness and damping of the Cartesian foot actuators (by name), in place.

    Each actuator ``{leg}_{x|z}_imp`` (and ``{leg}_y_imp`` in the 3d model) applies ``ctrl - k L - b dL/dt`` along its axis, ``L`` the
    foot-centre position relative to the hip site in the trunk frame: the instantaneous part of the
    Cartesian foot impedance, integrated implicitly by MuJoCo (``implicitfast``).

    Parameters
    ----------
    model : mujoco.MjModel
        A model compiled from ``quadruped.xml``.
    k : float
        Stiffness (N/m), >= 0.
    b : float
        Damping (N s/m), >= 0.
    """
    ids = leg_index(model).foot_axes.ravel()
    model.actuator_biasprm[ids, 1] = -k
    model.actuator_biasprm[ids, 2] = -b


def set_servo_gains(model, kp, kd):
    """Set the gains of the joint position servos (looked up by name; eight, twelve in 3d), in place.

    Parameters
    ----------
    model : mujoco.MjModel
        A model compiled from ``quadruped.xml``.
    kp : float
        Servo stiffness (N m/rad), >= 0; 0 with ``kd = 0`` switches the servos off.
    kd : float
        Servo damping (N m s/rad), >= 0.
    """
    idx = leg_index(model)
    servo = idx.servo.ravel() if idx.abad_servo is None else np.concatenate((idx.servo.ravel(), idx.abad_servo))
    model.actuator_gainprm[servo, 0] = kp
    model.actuator_biasprm[servo, 1] = -kp
    model.actuator_biasprm[servo, 2] = -kd


@dataclass(frozen=True)
class LegIndex:
    """MuJoCo indices of the model, per leg in ``LEGS`` order (numpy int arrays), from
    :func:`leg_index` (looked up by name).

    Parameters
    ----------
    qpos, dof : ndarray, shape (4, 2)
        ``qpos`` and dof addresses of (hip, knee).
    motor, servo, foot_imp : ndarray, shape (4, 2)
        Actuator ids: joint torque motors, joint position servos, Cartesian foot actuators (x, z).
    foot_geom, foot_site, lower_body : ndarray, shape (4,)
        Foot geom, foot site and lower-leg body ids.
    trunk_body, trunk_geom, floor_geom : int
        Ids of the trunk body, its collision box and the floor.
    trunk_qpos : ndarray, shape (3,)
        Planar model: ``qpos`` addresses of the trunk's x, z and pitch joints (``rootx``, ``rootz``,
        ``rooty``); 3d model: the addresses of x, z and the quaternion's first entry of ``root``.
    trunk_dof : ndarray, shape (3,)
        Dof addresses of the trunk's x, z and pitch rates (3d: x, z velocity and the y angular rate).
    kind : str
        ``"planar"`` or ``"3d"``.
    hip_offset : ndarray, shape (4, 3)
        Hip positions in the trunk frame (m): the hip sites (the hip-pitch joints at zero ab/ad).
    abad_qpos, abad_dof, abad_motor, abad_servo, foot_imp_y : ndarray, shape (4,), or None
        3d model: ``qpos``/dof addresses of the ab/ad joints, their torque motors and servos, and
        the lateral foot actuators (``{leg}_y_imp``); None in the planar model.
    """

    qpos: np.ndarray  # (4, 2) qpos addresses of hip, knee
    dof: np.ndarray  # (4, 2) dof addresses of hip, knee
    motor: np.ndarray  # (4, 2) torque actuator ids
    servo: np.ndarray  # (4, 2) position servo ids
    foot_imp: np.ndarray  # (4, 2) Cartesian foot actuator ids (x, z of the hip frame)
    foot_geom: np.ndarray  # (4,)
    foot_site: np.ndarray  # (4,)
    lower_body: np.ndarray  # (4,)
    trunk_body: int
    trunk_geom: int
    trunk_qpos: np.ndarray  # (3,) qpos addresses of x, z, pitch (3d: x, z, quaternion start)
    trunk_dof: np.ndarray  # (3,) dof addresses of x, z, pitch rates
    floor_geom: int
    hip_offset: np.ndarray  # (4, 3) hip position in the trunk frame
    kind: str = "planar"
    abad_qpos: np.ndarray = None  # (4,) 3d model only
    abad_dof: np.ndarray = None
    abad_motor: np.ndarray = None
    abad_servo: np.ndarray = None
    foot_imp_y: np.ndarray = None

    def _cols(self, a, b):
        return a if b is None else np.column_stack((a, b))

    @property
    def foot_axes(self):
        """Foot actuator ids per leg: ``(x, z)``, shape (4, 2); 3d: ``(x, z, y)``, shape (4, 3)."""
        return self._cols(self.foot_imp, self.foot_imp_y)

    @property
    def leg_dofs(self):
        """Dof addresses per leg: ``(hip, knee)``, shape (4, 2); 3d: ``(hip, knee, abad)``, shape (4, 3)."""
        return self._cols(self.dof, self.abad_dof)

    @property
    def leg_motors(self):
        """Torque motor ids per leg, in the order of :attr:`leg_dofs`."""
        return self._cols(self.motor, self.abad_motor)


def leg_index(model):
    """Look up every index the controllers and recorders need (by name, never by position).

    Parameters
    ----------
    model : mujoco.MjModel
        A model compiled from ``quadruped.xml``.

    Returns
    -------
    LegIndex

    Raises
    ------
    ParameterError
        If the model lacks a joint, actuator, geom, site or body of the expected name.
    """
    import mujoco

    def nid(kind, name):
        i = mujoco.mj_name2id(model, kind, name)
        if i < 0:
            raise ParameterError(f"model has no {kind.name} named {name!r}")
        return i

    J, A, G, S, B = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_GEOM,
                     mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_BODY)
    joints = [[nid(J, f"{leg}_{j}") for j in ("hip", "knee")] for leg in LEGS]
    return LegIndex(
        qpos=np.array([[model.jnt_qposadr[j] for j in jj] for jj in joints]),
        dof=np.array([[model.jnt_dofadr[j] for j in jj] for jj in joints]),
        motor=np.array([[nid(A, f"{leg}_{j}_tau") for j in ("hip", "knee")] for leg in LEGS]),
        servo=np.array([[nid(A, f"{leg}_{j}_pd") for j in ("hip", "knee")] for leg in LEGS]),
        foot_imp=np.array([[nid(A, f"{leg}_{a}_imp") for a in ("x", "z")] for leg in LEGS]),
        foot_geom=np.array([nid(G, f"{leg}_foot") for leg in LEGS]),
        foot_site=np.array([nid(S, f"{leg}_foot") for leg in LEGS]),
        lower_body=np.array([nid(B, f"{leg}_lower") for leg in LEGS]),
        trunk_body=nid(B, "trunk"),
        trunk_geom=nid(G, "trunk"),
        **_root(model, nid, J),
        floor_geom=nid(G, "floor"),
        hip_offset=np.array([model.site_pos[nid(S, f"{leg}_hip")] for leg in LEGS]),
        **_abad(model, nid, J, A),
    )


def _abad(model, nid, J, A):
    import mujoco

    if mujoco.mj_name2id(model, J, f"{LEGS[0]}_abad") < 0:  # planar legs
        return {}
    joints = [nid(J, f"{leg}_abad") for leg in LEGS]
    return {"abad_qpos": np.array([model.jnt_qposadr[j] for j in joints]),
            "abad_dof": np.array([model.jnt_dofadr[j] for j in joints]),
            "abad_motor": np.array([nid(A, f"{leg}_abad_tau") for leg in LEGS]),
            "abad_servo": np.array([nid(A, f"{leg}_abad_pd") for leg in LEGS]),
            "foot_imp_y": np.array([nid(A, f"{leg}_y_imp") for leg in LEGS])}


def _root(model, nid, J):
    import mujoco

    if mujoco.mj_name2id(model, J, "root") >= 0:  # free floating base
        j = nid(J, "root")
        a, v = model.jnt_qposadr[j], model.jnt_dofadr[j]
        return {"trunk_qpos": np.array([a, a + 2, a + 3]), "trunk_dof": np.array([v, v + 2, v + 4]), "kind": "3d"}
    joints = [nid(J, n) for n in ("rootx", "rootz", "rooty")]
    return {"trunk_qpos": np.array([model.jnt_qposadr[j] for j in joints]),
            "trunk_dof": np.array([model.jnt_dofadr[j] for j in joints]), "kind": "planar"}


def trunk_state(model, data, idx):
    """Trunk pose and rates by name, for both model kinds.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The model and its state.
    idx : LegIndex
        Name lookups of :func:`leg_index`.

    Returns
    -------
    ndarray, shape (6,)
        ``x, z`` of the trunk centre (m, world), ``pitch`` (rad, about +y, positive nose down),
        ``roll`` (rad, about +x; 0 in the planar model), ``zdot`` (m/s) and ``pitch rate`` (rad/s).
    """
    q, v = data.qpos, data.qvel
    if idx.kind == "planar":
        z0 = model.body_pos[idx.trunk_body][2]
        return np.array([q[idx.trunk_qpos[0]], q[idx.trunk_qpos[1]] + z0, q[idx.trunk_qpos[2]], 0.0,
                         v[idx.trunk_dof[1]], v[idx.trunk_dof[2]]])
    w, x, y, z = q[idx.trunk_qpos[2]:idx.trunk_qpos[2] + 4]
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    return np.array([q[idx.trunk_qpos[0]], q[idx.trunk_qpos[1]], pitch, roll, v[idx.trunk_dof[1]], v[idx.trunk_dof[2]]])


def set_trunk_height(model, data, idx, z):
    """Place the trunk centre at height ``z`` (m), in place (before ``mj_forward``).

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The model and its state.
    idx : LegIndex
        Name lookups of :func:`leg_index`.
    z : float
        Height of the trunk centre above the floor (m).
    """
    z0 = model.body_pos[idx.trunk_body][2] if idx.kind == "planar" else 0.0  # slide joints move from the body pos
    data.qpos[idx.trunk_qpos[1]] = z - z0


def leg_fk(q, l1=DIMS.l_upper, l2=DIMS.l_lower):
    """Foot position ``(x, z)`` in the hip frame from joint angles ``q[..., (hip, knee)]``.

    ``x = -l1 sin q1 - l2 sin(q1 + q2)``, ``z = -l1 cos q1 - l2 cos(q1 + q2)``; vectorised.

    Parameters
    ----------
    q : array_like, shape (..., 2)
        Hip and knee angles (rad).
    l1, l2 : float
        Upper and lower segment lengths (m); default the model's.

    Returns
    -------
    ndarray, shape (..., 2)
    """
    q = np.asarray(q, dtype=float)
    q1, q12 = q[..., 0], q[..., 0] + q[..., 1]
    return np.stack((-l1 * np.sin(q1) - l2 * np.sin(q12), -l1 * np.cos(q1) - l2 * np.cos(q12)), axis=-1)


def leg_ik(p, l1=DIMS.l_upper, l2=DIMS.l_lower, clip=False):
    """Joint angles ``(hip, knee)`` placing the foot at ``p[..., (x, z)]`` (hip frame), knee back.

    Closed-form two-link inverse kinematics, vectorised over any leading shape.  With
    ``clip=True`` (used inside the controllers) an unreachable target is replaced by the nearest
    reachable radius instead of raising.

    Parameters
    ----------
    p : array_like, shape (..., 2)
        Foot targets ``(x, z)`` in the hip frame (m).
    l1, l2 : float
        Upper and lower segment lengths (m); default the model's.
    clip : bool
        Replace unreachable targets by the nearest reachable radius instead of raising.

    Returns
    -------
    ndarray, shape (..., 2)
        ``(hip, knee)`` angles (rad), knee < 0.

    Raises
    ------
    ParameterError
        If a target is out of reach (``|l1 - l2| <= |p| <= l1 + l2`` violated) and not ``clip``.
    """
    p = np.asarray(p, dtype=float)
    u, v = -p[..., 0], -p[..., 1]  # backward and downward components
    r2 = u * u + v * v
    c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if clip:
        c2 = np.clip(c2, -1.0, 1.0)
    elif np.any(np.abs(c2) > 1.0):
        raise ParameterError(
            f"foot target out of reach: |p| must be in [{abs(l1 - l2):g}, {l1 + l2:g}] m, "
            f"got {np.sqrt(r2).max():g}")
    q2 = -np.arccos(c2)
    q1 = np.arctan2(u, v) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
    return np.stack((q1, q2), axis=-1)
