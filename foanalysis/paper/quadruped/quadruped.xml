<!--
  Quadruped of the paper's Sec. 4.2 (Fig. 10): trunk 2 kg, each upper leg 0.5 kg, each lower leg
  0.5 kg (total 6 kg, the paper's masses), two actuated hinges per leg (hip, knee) about the lateral
  y axis.

  Geometry and drive, where the paper is silent, from MIT Mini Cheetah (Katz, Di Carlo, Kim,
  "Mini Cheetah: A Platform for Pushing the Limits of Dynamic Quadruped Control", ICRA 2019; the
  values as in MiniCheetah.h of the open-source mit-biomimetics/Cheetah-Software), a ~9 kg robot,
  the closest published size class to the paper's 6 kg:
    upper leg (hip link) 0.209 m, lower leg (knee link) 0.175 m (MiniCheetah.h _hipLinkLength,
    _kneeLinkLength); hips at x = +-0.19 m (_bodyLength 0.38 / 2) and y = +-0.111 m (_bodyWidth / 2
    + _abadLinkLength = 0.049 + 0.062; the ab/ad joint exists in the 3d model only, see below);
    trunk box 0.40 x 0.098 x 0.10 m (_bodyLength x _bodyWidth x _bodyHeight, rounded up to cover
    the hips); gear ratios 6 (hip) and 9.33 (knee) on a rotor of 63e-6 kg m^2 about its axis give
    the armature (reflected rotor inertia) 63e-6 x 6^2 = 0.00227 and 63e-6 x 9.33^2 = 0.00548 kg m^2;
    joint damping 0.01 N m s/rad (_jointDamping).  Mini Cheetah's dry joint friction (0.2 N m) is
    not modelled.
  Ours, not from that source (stated so, not cited): the spherical foot of radius 0.02 m, the joint
  limits (hip +-1.6 rad, knee -2.8..-0.05 rad: knees back), and the inertias, which follow the
  paper's masses: slender rods m l^2 / 12 about their centre, a uniform box for the trunk.

  The 3d model (model.load_model(kind="3d")) adds a hip ab/ad (roll) joint per leg, built from the
  "abad" default class and the custom numeric "abad_offset" below: a free floating base replaces
  the three root joints, and each upper leg hangs from an ab/ad body whose hinge turns about the
  trunk's +x axis at x = +-0.19, y = +-0.049 m (MiniCheetah.h abadLocation = (_bodyLength,
  _bodyWidth, 0) / 2), the hip-pitch joint _abadLinkLength = 0.062 m further out (so the feet stand
  at y = +-0.111 m as in the planar model); ab/ad armature 63e-6 x 6^2 = 0.00227 kg m^2
  (_abadGearRatio 6, the same rotor).  Ours: the ab/ad range +-0.8 rad, and the ab/ad body's mass
  1e-6 kg (MuJoCo needs a positive mass on a moving body; the paper's masses carry no ab/ad link,
  so the 0.54 kg of Mini Cheetah's is not added).  Per leg it also adds an ab/ad torque motor
  ({leg}_abad_tau), an ab/ad position servo ({leg}_abad_pd, like the others) and a lateral foot
  actuator {leg}_y_imp (y of the trunk frame), so the Cartesian foot impedance acts in 3D through
  the 3x3 leg Jacobian (foanalysis.quadruped.cartesian).  The planar model has none of these (its legs cannot leave the sagittal
  plane: an ab/ad joint would be locked there anyway), so its numbers are those of the 2-DOF legs.

  Roll-over is prevented in the planar model by a planar constraint: the trunk has only x (forward), z (up) and pitch
  degrees of freedom (slide, slide, hinge), so the robot moves in the sagittal plane while its four
  feet still touch the ground at y = +-0.111 m.

  Contact: only the feet and the trunk collide with the floor (contype/conaffinity bits); a trunk
  contact is a fall.  solref/solimp are set on every geom by model.load_model (default
  solref = (0.005, 1), MuJoCo's default solimp); friction 1.0, pyramidal cone, condim 3.
  Physics: 1 ms step, implicitfast integrator (actuator damping is then implicit).

  Actuators: 8 torque motors (the feed-forward of both controllers, the PD's velocity feed-forward
  in the servo form), 8 joint position servos kp = 1e3, kv = 1e2 (the joint reading of the
  paper's PD, pd_mode="servo"; zeroed otherwise) and 8 Cartesian foot actuators (site
  transmission from the hip site to the foot site, x and z of the trunk frame): force = ctrl -
  k (foot - hip) - b d(foot - hip)/dt, the instantaneous part of the Cartesian foot impedance
  (foanalysis.quadruped.cartesian), integrated implicitly by MuJoCo; k = b = 0 (inactive) unless a
  Cartesian controller sets them.
-->
<mujoco model="foanalysis_quadruped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81" cone="pyramidal"/>

  <default>
    <geom friction="1.0 0.005 0.0001" condim="3" contype="0" conaffinity="0"/>
    <joint damping="0.01"/>
    <default class="hip">
      <joint type="hinge" axis="0 1 0" range="-1.6 1.6" armature="0.00227"/>
    </default>
    <default class="abad">
      <joint type="hinge" axis="1 0 0" range="-0.8 0.8" armature="0.00227"/>
    </default>
    <default class="knee">
      <joint type="hinge" axis="0 1 0" range="-2.8 -0.05" armature="0.00548"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" contype="1" conaffinity="2" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="upper">
      <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.209" rgba="0.8 0.4 0.2 1"/>
    </default>
    <default class="lower">
      <geom type="capsule" size="0.012" fromto="0 0 0 0 0 -0.175" rgba="0.3 0.5 0.8 1"/>
    </default>
  </default>

  <custom>
    <!-- 3d model only: lateral offset ab/ad axis -> hip-pitch joint (MiniCheetah.h _abadLinkLength) -->
    <numeric name="abad_offset" data="0.062"/>
  </custom>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="20 2 0.1" contype="2" conaffinity="1" rgba="0.8 0.8 0.8 1"/>
    <body name="trunk" pos="0 0 0.42">
      <joint name="rootx" type="slide" axis="1 0 0"/>
      <joint name="rootz" type="slide" axis="0 0 1"/>
      <joint name="rooty" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.0032673 0.0283333 0.0282673"/>
      <geom name="trunk" type="box" size="0.2 0.049 0.05" contype="1" conaffinity="2" rgba="0.6 0.6 0.6 1"/>
      <site name="imu" pos="0 0 0"/>
      <!-- hip frames (trunk-aligned) for the Cartesian foot impedance actuators below -->
      <site name="FL_hip" pos="0.19 0.111 0"/>
      <site name="FR_hip" pos="0.19 -0.111 0"/>
      <site name="RL_hip" pos="-0.19 0.111 0"/>
      <site name="RR_hip" pos="-0.19 -0.111 0"/>

      <body name="FL_upper" pos="0.19 0.111 0">
        <joint name="FL_hip" class="hip"/>
        <inertial pos="0 0 -0.1045" mass="0.5" diaginertia="0.0018200 0.0018200 0.0000563"/>
        <geom class="upper"/>
        <body name="FL_lower" pos="0 0 -0.209">
          <joint name="FL_knee" class="knee"/>
          <inertial pos="0 0 -0.0875" mass="0.5" diaginertia="0.0012760 0.0012760 0.0000360"/>
          <geom class="lower"/>
          <geom name="FL_foot" class="foot" pos="0 0 -0.175" mass="0"/>
          <site name="FL_foot" pos="0 0 -0.175"/>
        </body>
      </body>

      <body name="FR_upper" pos="0.19 -0.111 0">
        <joint name="FR_hip" class="hip"/>
        <inertial pos="0 0 -0.1045" mass="0.5" diaginertia="0.0018200 0.0018200 0.0000563"/>
        <geom class="upper"/>
        <body name="FR_lower" pos="0 0 -0.209">
          <joint name="FR_knee" class="knee"/>
          <inertial pos="0 0 -0.0875" mass="0.5" diaginertia="0.0012760 0.0012760 0.0000360"/>
          <geom class="lower"/>
          <geom name="FR_foot" class="foot" pos="0 0 -0.175" mass="0"/>
          <site name="FR_foot" pos="0 0 -0.175"/>
        </body>
      </body>

      <body name="RL_upper" pos="-0.19 0.111 0">
        <joint name="RL_hip" class="hip"/>
        <inertial pos="0 0 -0.1045" mass="0.5" diaginertia="0.0018200 0.0018200 0.0000563"/>
        <geom class="upper"/>
        <body name="RL_lower" pos="0 0 -0.209">
          <joint name="RL_knee" class="knee"/>
          <inertial pos="0 0 -0.0875" mass="0.5" diaginertia="0.0012760 0.0012760 0.0000360"/>
          <geom class="lower"/>
          <geom name="RL_foot" class="foot" pos="0 0 -0.175" mass="0"/>
          <site name="RL_foot" pos="0 0 -0.175"/>
        </body>
      </body>

      <body name="RR_upper" pos="-0.19 -0.111 0">
        <joint name="RR_hip" class="hip"/>
        <inertial pos="0 0 -0.1045" mass="0.5" diaginertia="0.0018200 0.0018200 0.0000563"/>
        <geom class="upper"/>
        <body name="RR_lower" pos="0 0 -0.209">
          <joint name="RR_knee" class="knee"/>
          <inertial pos="0 0 -0.0875" mass="0.5" diaginertia="0.0012760 0.0012760 0.0000360"/>
          <geom class="lower"/>
          <geom name="RR_foot" class="foot" pos="0 0 -0.175" mass="0"/>
          <site name="RR_foot" pos="0 0 -0.175"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FL_hip_tau" joint="FL_hip"/>
    <motor name="FL_knee_tau" joint="FL_knee"/>
    <motor name="FR_hip_tau" joint="FR_hip"/>
    <motor name="FR_knee_tau" joint="FR_knee"/>
    <motor name="RL_hip_tau" joint="RL_hip"/>
    <motor name="RL_knee_tau" joint="RL_knee"/>
    <motor name="RR_hip_tau" joint="RR_hip"/>
    <motor name="RR_knee_tau" joint="RR_knee"/>
    <position name="FL_hip_pd" joint="FL_hip" kp="1000" kv="100"/>
    <position name="FL_knee_pd" joint="FL_knee" kp="1000" kv="100"/>
    <position name="FR_hip_pd" joint="FR_hip" kp="1000" kv="100"/>
    <position name="FR_knee_pd" joint="FR_knee" kp="1000" kv="100"/>
    <position name="RL_hip_pd" joint="RL_hip" kp="1000" kv="100"/>
    <position name="RL_knee_pd" joint="RL_knee" kp="1000" kv="100"/>
    <position name="RR_hip_pd" joint="RR_hip" kp="1000" kv="100"/>
    <position name="RR_knee_pd" joint="RR_knee" kp="1000" kv="100"/>
    <general name="FL_x_imp" site="FL_foot" refsite="FL_hip" gear="1 0 0 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="FL_z_imp" site="FL_foot" refsite="FL_hip" gear="0 0 1 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="FR_x_imp" site="FR_foot" refsite="FR_hip" gear="1 0 0 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="FR_z_imp" site="FR_foot" refsite="FR_hip" gear="0 0 1 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="RL_x_imp" site="RL_foot" refsite="RL_hip" gear="1 0 0 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="RL_z_imp" site="RL_foot" refsite="RL_hip" gear="0 0 1 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="RR_x_imp" site="RR_foot" refsite="RR_hip" gear="1 0 0 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
    <general name="RR_z_imp" site="RR_foot" refsite="RR_hip" gear="0 0 1 0 0 0" biastype="affine" gainprm="1" biasprm="0 0 0"/>
  </actuator>
</mujoco>
