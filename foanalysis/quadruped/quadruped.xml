<!--
  Quadruped of the paper's Sec. 4.2 (Fig. 10): trunk 2 kg, each upper leg 0.5 kg, each lower leg
  0.5 kg (total 6 kg), two actuated hinges per leg (hip, knee) about the lateral y axis.

  Dimensions (not printed in the paper; chosen for a 6 kg robot and stated in model.py):
    trunk box 0.40 x 0.20 x 0.06 m; hips at x = +-0.15 m, y = +-0.13 m; upper and lower leg
    0.20 m each; spherical foot of radius 0.02 m centred at the end of the lower leg.
  Masses and inertias are given explicitly (<inertial>) so they are exactly the paper's values and
  do not depend on the collision geometry: slender rods m l^2 / 12 about their centre.

  Roll-over is prevented by a planar constraint: the trunk has only x (forward), z (up) and pitch
  degrees of freedom (slide, slide, hinge), so the robot moves in the sagittal plane while its four
  feet still touch the ground at y = +-0.13 m.

  Contact: only the feet and the trunk collide with the floor (contype/conaffinity bits); a trunk
  contact is a fall.  solref/solimp are set on every geom by model.load_model (default
  solref = (0.005, 1), MuJoCo's default solimp); friction 1.0, pyramidal cone, condim 3.
  Physics: 1 ms step, implicitfast integrator (the joint servos' damping kv is then implicit).
  Joints: armature 0.002 kg m^2 (reflected rotor inertia of a geared motor, e.g. 5e-5 kg m^2 x
  6.3^2) and damping 0.01 N m s/rad.  Without armature the stiff servos (kp = 1e3) on the
  1.7e-3 kg m^2 segments chatter on a timeconst 0.005 floor at a 1 ms step.

  Actuators: 8 torque motors (ids 0-7, used by the FO impedance controller and for the PD's
  velocity feed-forward) and 8 position servos kp = 1e3, kv = 1e2 (ids 8-15, the joint PD of
  Sec. 4.2); load_model zeroes the servos for the FO impedance run.
  8 Cartesian foot actuators (site transmission from the hip site to the foot site, x and z of the
  trunk frame): force = ctrl - k (foot - hip) - b d(foot - hip)/dt, the instantaneous part of the
  Cartesian foot impedance (foanalysis.quadruped.cartesian), integrated implicitly by MuJoCo;
  k = b = 0 (inactive) unless a Cartesian controller sets them.
-->
<mujoco model="foanalysis_quadruped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81" cone="pyramidal"/>

  <default>
    <geom friction="1.0 0.005 0.0001" condim="3" contype="0" conaffinity="0"/>
    <joint damping="0.01" armature="0.002"/>
    <default class="hip">
      <joint type="hinge" axis="0 1 0" range="-1.6 1.6"/>
    </default>
    <default class="knee">
      <joint type="hinge" axis="0 1 0" range="-2.8 -0.05"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" contype="1" conaffinity="2" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="upper">
      <geom type="capsule" size="0.015" fromto="0 0 0 0 0 -0.2" rgba="0.8 0.4 0.2 1"/>
    </default>
    <default class="lower">
      <geom type="capsule" size="0.012" fromto="0 0 0 0 0 -0.2" rgba="0.3 0.5 0.8 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="20 2 0.1" contype="2" conaffinity="1" rgba="0.8 0.8 0.8 1"/>
    <body name="trunk" pos="0 0 0.42">
      <joint name="rootx" type="slide" axis="1 0 0"/>
      <joint name="rootz" type="slide" axis="0 0 1"/>
      <joint name="rooty" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.0072667 0.0272667 0.0333333"/>
      <geom name="trunk" type="box" size="0.2 0.1 0.03" contype="1" conaffinity="2" rgba="0.6 0.6 0.6 1"/>
      <site name="imu" pos="0 0 0"/>
      <!-- hip frames (trunk-aligned) for the Cartesian foot impedance actuators below -->
      <site name="FL_hip" pos="0.15 0.13 0"/>
      <site name="FR_hip" pos="0.15 -0.13 0"/>
      <site name="RL_hip" pos="-0.15 0.13 0"/>
      <site name="RR_hip" pos="-0.15 -0.13 0"/>

      <body name="FL_upper" pos="0.15 0.13 0">
        <joint name="FL_hip" class="hip"/>
        <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000563"/>
        <geom class="upper"/>
        <body name="FL_lower" pos="0 0 -0.2">
          <joint name="FL_knee" class="knee"/>
          <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000360"/>
          <geom class="lower"/>
          <geom name="FL_foot" class="foot" pos="0 0 -0.2" mass="0"/>
          <site name="FL_foot" pos="0 0 -0.2"/>
        </body>
      </body>

      <body name="FR_upper" pos="0.15 -0.13 0">
        <joint name="FR_hip" class="hip"/>
        <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000563"/>
        <geom class="upper"/>
        <body name="FR_lower" pos="0 0 -0.2">
          <joint name="FR_knee" class="knee"/>
          <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000360"/>
          <geom class="lower"/>
          <geom name="FR_foot" class="foot" pos="0 0 -0.2" mass="0"/>
          <site name="FR_foot" pos="0 0 -0.2"/>
        </body>
      </body>

      <body name="RL_upper" pos="-0.15 0.13 0">
        <joint name="RL_hip" class="hip"/>
        <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000563"/>
        <geom class="upper"/>
        <body name="RL_lower" pos="0 0 -0.2">
          <joint name="RL_knee" class="knee"/>
          <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000360"/>
          <geom class="lower"/>
          <geom name="RL_foot" class="foot" pos="0 0 -0.2" mass="0"/>
          <site name="RL_foot" pos="0 0 -0.2"/>
        </body>
      </body>

      <body name="RR_upper" pos="-0.15 -0.13 0">
        <joint name="RR_hip" class="hip"/>
        <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000563"/>
        <geom class="upper"/>
        <body name="RR_lower" pos="0 0 -0.2">
          <joint name="RR_knee" class="knee"/>
          <inertial pos="0 0 -0.1" mass="0.5" diaginertia="0.0016667 0.0016667 0.0000360"/>
          <geom class="lower"/>
          <geom name="RR_foot" class="foot" pos="0 0 -0.2" mass="0"/>
          <site name="RR_foot" pos="0 0 -0.2"/>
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
