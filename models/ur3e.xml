<!--
UR3e arm with a two-finger parallel gripper (Robotiq Hand-E stand-in) for the motion-planning task
(thesis §3, §4.1.3; SPEC §1a). Written from the UR3e DH parameters; no meshes, no contacts.

Frames. World z is up, the table is the plane z = 0 through the base, and the FRONT of the robot is
the +y half-space. All joints at 0 is the home pose: the arm points straight up, the tool points
sideways along -x. Positive shoulder/elbow angles tilt the arm towards +y, so the Table 4.1 ranges
(degrees) sweep the front of the robot above the table:
  base_joint    axis +z (through the base)          [-90, 90]    (+90: arm plane turns towards -x)
  shoulder_joint axis -x at height d1                [0, 90]      (90: upper arm horizontal, along +y)
  elbow_joint   axis -x, a2 above the shoulder       [0, 150]
  wrist1_joint  axis -x, a3 above the elbow, d4 to -x [-180, 180]
  wrist2_joint  axis +z at home, through wrist1 axis [-180, 0]    (-90: tool points to +y)
  wrist3_joint  axis -x at home, d5 above wrist1     held at 0     (range +-360 for completeness)
Joints are unlimited in the physics (limited="false": no constraint rows, nothing for the solver
to do); the ranges are enforced on the targets by the env (asp_jax/envs/ur3e/task.py) and checked
against jnt_range below by tests/test_ur3e.py.

Kinematics (UR3e DH, metres): d1 = 0.15185 (shoulder height), a2 = 0.24355 (shoulder-elbow axes),
a3 = 0.2132 (elbow-wrist1 axes), d4 = 0.13105 (lateral offset of the wrist along the parallel axes),
d5 = 0.08535 (wrist1 axis to wrist3 axis, along wrist2), d6 = 0.0921 (wrist2 axis to flange, along
wrist3). The gripper adds a 0.15 m tool: site `ee` lies between the fingertips 0.15 m past the
flange (Hand-E ~0.15 m flange-to-fingertip), i.e. 0.2421 m from the wrist2 axis.
Masses (UR's published link masses, kg): shoulder 1.98, upper arm 3.4445, forearm 1.437,
wrist1 0.871, wrist2 0.805, wrist3 0.261; gripper body 0.86 (Hand-E ~0.86 kg), fingers 0.04 each.
Inertias: thin rods / cylinders of those masses along each link (approximate).

Actuation: joint PD position servos, force = kp (target - q) - kv qdot, clamped to UR3e's maximum
joint torques (54, 54, 28, 9, 9, 9 Nm) by the JOINT's actuatorfrcrange (which clamps qfrc_actuator),
not by the actuator's forcerange. Why: with an actuator forcerange, MuJoCo C's implicit integrator drops
a clamped actuator's kv from its velocity derivative (mjd_actuator_vel skips actuators at their force
limit) while MJX keeps it (mjx deriv_smooth_vel ignores forcerange), and every +-3 deg target change
asks base/shoulder for ~270-340 Nm, so the two simulators diverged (0.027 rad / 0.017 m after 100
decisions). Neither C nor MJX looks at the joint actuatorfrcrange in the derivative, so both now
integrate (M + dt kv) qacc = clamped force - bias the same way and agree to float32 rounding
(tests/test_gym.py, asp_jax/envs/ur3e/chain.py ChainDynamics does the same). The torque applied to the joint
never exceeds the limits; actuator_force reports the unclamped servo command. (Moving kv into joint
damping does not work here: a passive damper is not clamped, caps the speed at limit/damping, and
the best grid point for the base still left 9 % residual with 3 % overshoot after 0.1 s.) Gravity is compensated (body gravcomp = 1), as
UR's own controller does, so the PD has no steady-state sag. armature = reflected rotor inertia of the
joint drives (kg m^2: 0.2 base/shoulder, 0.3 elbow, 0.05 wrists; plausible for ~100:1 harmonic drives).
While a servo is clamped it accelerates at limit / (M + armature + dt kv), so base/shoulder armature is
kept small (with 0.6 the best gains found left 5.2 % residual); base link inertia varies 0.05..1.19 kg m^2
over the ranges.
Gains (kp Nm/rad, kv Nm s/rad), tuned by a grid search over 28 poses (home, arm horizontal, 26 random
in the ranges), +-3 deg target steps on each joint, this model (MuJoCo C = MJX):
  base 5200/165, shoulder 6500/200, elbow 3000/90, wrist1 360/13, wrist2 1000/24, wrist3 360/13,
  fingers 100/20 (N/m, N s/m; held open).
Measured tracking of a 3 deg target step, worst case over those poses, after one control period
(10 steps = 0.1 s): residual error base 3.7 %, shoulder 3.8 %, elbow 1.9 %, wrist1 2.2 %, wrist2 0.9 %
of the step; overshoot at most 1.4 % of the step (0.04 deg). tests/test_ur3e.py re-measures this
(residual < 5 %, overshoot < 2 %). Under consecutive +3 deg decisions the joint advances ~2.9-3.0 deg
per 0.1 s (e.g. base 72.6 deg after 25 decisions, elbow 92.9 deg after 31, from 0).
Integrator implicitfast at timestep 0.01 s (100 Hz), one decision per 10 steps (10 Hz): the kv
damping is integrated implicitly, so these stiff gains are stable (Euler integrates kv explicitly).

Reachability: damped least-squares IK (MuJoCo C, 8 starts, ranges enforced) reaches 100 % of 2000
goals from each sampler (spherical eq. 4.3 and uniform in volume) within 0.05 m; 99.85 % / 99.95 %
within 0.01 m; worst IK distance 0.045 / 0.049 m (near the base at table level)
(bench/bench_env.py, option reach with 2000 goals; tests/test_ur3e.py checks >= 95 % on 150 goals each).
-->
<mujoco model="ur3e">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast">
    <!-- no contacts, no constraints: the MJX step is only smooth dynamics -->
    <flag contact="disable" constraint="disable" frictionloss="disable" warmstart="disable"/>
  </option>

  <default>
    <geom contype="0" conaffinity="0" group="1" density="0"/>
    <joint type="hinge" limited="false" damping="0"/>
    <!-- UR joint sizes: torque limits 54 / 28 / 9 Nm on the joint (actuatorfrcrange, see the header);
         armature = reflected rotor inertia (kg m^2) -->
    <default class="size3">
      <joint armature="0.2" actuatorfrcrange="-54 54"/>
    </default>
    <default class="size2">
      <joint armature="0.3" actuatorfrcrange="-28 28"/>
    </default>
    <default class="size1">
      <joint armature="0.05" actuatorfrcrange="-9 9"/>
    </default>
    <default class="finger">
      <joint type="slide" armature="0.1" limited="false" actuatorfrcrange="-185 185"/>
      <position kp="100" kv="20"/>
    </default>
  </default>

  <worldbody>
    <geom name="table" type="plane" size="1 1 0.01" rgba="0.8 0.8 0.75 1" group="0"/>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom name="base" type="cylinder" pos="0 0 0.04" size="0.064 0.04" rgba="0.6 0.6 0.65 1"/>
    <body name="shoulder_link" pos="0 0 0.15185" gravcomp="1">
      <inertial pos="0 0 -0.03" mass="1.98" diaginertia="0.0054 0.0054 0.0041"/>
      <joint name="base_joint" axis="0 0 1" pos="0 0 0" class="size3" range="-1.5707963 1.5707963"/>
      <geom type="cylinder" fromto="0 0 -0.11 0 0 0.02" size="0.045" rgba="0.3 0.5 0.8 1"/>
      <geom type="cylinder" fromto="0.06 0 0 -0.06 0 0" size="0.045" rgba="0.3 0.5 0.8 1"/>
      <body name="upper_arm_link" pos="0 0 0" gravcomp="1">
        <inertial pos="0 0 0.121775" mass="3.4445" diaginertia="0.0188 0.0188 0.0035"/>
        <joint name="shoulder_joint" axis="-1 0 0" class="size3" range="0 1.5707963"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.24355" size="0.04" rgba="0.7 0.7 0.7 1"/>
        <body name="forearm_link" pos="0 0 0.24355" gravcomp="1">
          <inertial pos="0 0 0.1066" mass="1.437" diaginertia="0.0060 0.0060 0.0008"/>
          <joint name="elbow_joint" axis="-1 0 0" class="size2" range="0 2.6179939"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.2132" size="0.033" rgba="0.7 0.7 0.7 1"/>
          <geom type="cylinder" fromto="0 0 0.2132 -0.13105 0 0.2132" size="0.03" rgba="0.3 0.5 0.8 1"/>
          <body name="wrist1_link" pos="-0.13105 0 0.2132" gravcomp="1">
            <inertial pos="0 0 0.04" mass="0.871" diaginertia="0.0012 0.0012 0.0008"/>
            <joint name="wrist1_joint" axis="-1 0 0" class="size1" range="-3.1415927 3.1415927"/>
            <geom type="cylinder" fromto="0 0 0 0 0 0.08535" size="0.03" rgba="0.3 0.5 0.8 1"/>
            <body name="wrist2_link" pos="0 0 0" gravcomp="1">
              <inertial pos="0 0 0.08535" mass="0.805" diaginertia="0.0008 0.0008 0.0006"/>
              <joint name="wrist2_joint" axis="0 0 1" class="size1" range="-3.1415927 0"/>
              <geom type="cylinder" fromto="0.03 0 0.08535 -0.0921 0 0.08535" size="0.03" rgba="0.3 0.5 0.8 1"/>
              <body name="wrist3_link" pos="0 0 0.08535" gravcomp="1">
                <!-- wrist3 (0.261 kg at the flange) + gripper body (0.86 kg, centre 0.05 m past the flange) -->
                <inertial pos="-0.1306 0 0" mass="1.121" diaginertia="0.0010 0.0030 0.0030"/>
                <joint name="wrist3_joint" axis="-1 0 0" class="size1" range="-6.2831853 6.2831853"/>
                <geom type="cylinder" fromto="-0.0821 0 0 -0.0921 0 0" size="0.032" rgba="0.2 0.2 0.2 1"/>
                <geom name="gripper" type="box" pos="-0.1421 0 0" size="0.05 0.04 0.045" rgba="0.15 0.15 0.15 1"/>
                <site name="flange" pos="-0.0921 0 0" size="0.005"/>
                <site name="ee" pos="-0.2421 0 0" size="0.008" rgba="1 0 0 1"/>
                <body name="left_finger" pos="-0.2171 0 0.0375" gravcomp="1">
                  <inertial pos="0 0 0" mass="0.04" diaginertia="1e-5 1e-5 1e-5"/>
                  <joint name="left_finger_joint" axis="0 0 -1" class="finger" range="0 0.025"/>
                  <geom type="box" size="0.025 0.01 0.0075" rgba="0.4 0.4 0.4 1"/>
                </body>
                <body name="right_finger" pos="-0.2171 0 -0.0375" gravcomp="1">
                  <inertial pos="0 0 0" mass="0.04" diaginertia="1e-5 1e-5 1e-5"/>
                  <joint name="right_finger_joint" axis="0 0 1" class="finger" range="0 0.025"/>
                  <geom type="box" size="0.025 0.01 0.0075" rgba="0.4 0.4 0.4 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="base" joint="base_joint" kp="5200" kv="165" class="size3" ctrlrange="-1.5707963 1.5707963"/>
    <position name="shoulder" joint="shoulder_joint" kp="6500" kv="200" class="size3" ctrlrange="0 1.5707963"/>
    <position name="elbow" joint="elbow_joint" kp="3000" kv="90" class="size2" ctrlrange="0 2.6179939"/>
    <position name="wrist1" joint="wrist1_joint" kp="360" kv="13" class="size1" ctrlrange="-3.1415927 3.1415927"/>
    <position name="wrist2" joint="wrist2_joint" kp="1000" kv="24" class="size1" ctrlrange="-3.1415927 0"/>
    <position name="wrist3" joint="wrist3_joint" kp="360" kv="13" class="size1" ctrlrange="-6.2831853 6.2831853"/>
    <position name="left_finger" joint="left_finger_joint" class="finger" ctrlrange="0 0.025"/>
    <position name="right_finger" joint="right_finger_joint" class="finger" ctrlrange="0 0.025"/>
  </actuator>
</mujoco>
