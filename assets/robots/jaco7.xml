<!-- stylecost 7-DOF arm: kinematics of the Kinova Jaco 2 7-DOF spherical-wrist arm
     (j2s7s300), link lengths from Kinova's published DH table:
       D1 = 0.2755 (base to shoulder), D2 + D3 = 0.4100 (shoulder to elbow),
       e2 = 0.0098 (elbow lateral offset), D4 + D5 = 0.3111 (elbow to wrist),
       D6 = 0.1038 (wrist to joint 7), D7 = 0.1600 (joint 7 to hand centre).
     Angles: q = 0 is the arm straight up (Kinova's 180 deg for joints 2, 4, 6).
     Units: metres, kilograms, radians, newton-metres. Frames: z up.
     A robot model (assets/robots/jaco7.yaml): stylecost composes it into a scene at the
     scene's robot_mount body (sim/scene_compose.h); the base frame is the mount's. -->
<mujoco model="jaco7">
  <compiler angle="radian" autolimits="true"/>
  <!-- Explicit Euler: the tracking controller picks per-joint gains with Kd dt / I far below 2,
       and MuJoCo 2.2.2's implicit integrator costs ~8 us more per step on this arm. -->
  <option timestep="0.002" integrator="Euler"/>
  <default>
    <default class="jaco">
      <joint type="hinge" limited="true" damping="0.5"/>
      <geom material="jaco_blue" condim="3" contype="1" conaffinity="1"/>
      <motor ctrllimited="true"/>
    </default>
  </default>
  <asset>
    <material name="jaco_blue" rgba="0.25 0.35 0.55 1"/>
    <material name="jaco_dark" rgba="0.15 0.15 0.17 1"/>
  </asset>
  <contact>
    <!-- The shoulder housing sits on the base: they touch by design. -->
    <exclude body1="base" body2="shoulder"/>
  </contact>
  <actuator>
    <!-- Kinova K-75+ (joints 1-4, 30.5 N m peak) and K-58 (joints 5-7, 6.8 N m peak) actuators. -->
    <motor name="m1" joint="j1" ctrlrange="-30.5 30.5" class="jaco"/>
    <motor name="m2" joint="j2" ctrlrange="-30.5 30.5" class="jaco"/>
    <motor name="m3" joint="j3" ctrlrange="-30.5 30.5" class="jaco"/>
    <motor name="m4" joint="j4" ctrlrange="-30.5 30.5" class="jaco"/>
    <motor name="m5" joint="j5" ctrlrange="-6.8 6.8" class="jaco"/>
    <motor name="m6" joint="j6" ctrlrange="-6.8 6.8" class="jaco"/>
    <motor name="m7" joint="j7" ctrlrange="-6.8 6.8" class="jaco"/>
  </actuator>
  <worldbody>
    <body name="base" childclass="jaco">
      <site name="base" pos="0 0 0" size="0.01" rgba="1 0 0 0"/>
      <inertial pos="0 0 0.08" mass="0.46" diaginertia="0.00095 0.00095 0.00037"/>
      <geom name="base_g" type="cylinder" size="0.045 0.0783" pos="0 0 0.0783" material="jaco_dark"/>
      <body name="shoulder" pos="0 0 0.1566">
        <inertial pos="0 -0.002 0.06" mass="0.7477" diaginertia="0.00152 0.00152 0.00059"/>
        <joint name="j1" axis="0 0 1" range="-6.2832 6.2832" armature="0.05"/>
        <geom name="shoulder_g" type="capsule" fromto="0 0 0.035 0 0 0.095" size="0.045"/>
        <body name="upper_arm" pos="0 0 0.1189">
          <inertial pos="0 0 0.1" mass="0.8447" diaginertia="0.00401 0.00401 0.00068"/>
          <joint name="j2" axis="0 1 0" range="-2.3213 2.3213" armature="0.05"/>
          <geom name="upper_arm_g" type="capsule" fromto="0 0 0.04 0 0 0.18" size="0.045"/>
          <body name="upper_arm_2" pos="0 0 0.205">
            <inertial pos="0 0 0.1" mass="0.8447" diaginertia="0.00401 0.00401 0.00068"/>
            <joint name="j3" axis="0 0 1" range="-6.2832 6.2832" armature="0.05"/>
            <geom name="upper_arm_2_g" type="capsule" fromto="0 0 0.02 0 0 0.17" size="0.045"/>
            <body name="forearm" pos="0 -0.0098 0.205">
              <inertial pos="0 0 0.1" mass="0.6763" diaginertia="0.00244 0.00244 0.00043"/>
              <joint name="j4" axis="0 1 0" range="-2.6180 2.6180" armature="0.05"/>
              <geom name="forearm_g" type="capsule" fromto="0 0 0.05 0 0 0.185" size="0.04"/>
              <body name="wrist_1" pos="0 0 0.2073">
                <inertial pos="0 0 0.05" mass="0.463" diaginertia="0.00043 0.00043 0.00023"/>
                <joint name="j5" axis="0 0 1" range="-6.2832 6.2832" armature="0.02"/>
                <geom name="wrist_1_g" type="capsule" fromto="0 0 0.0 0 0 0.06" size="0.035"/>
                <body name="wrist_2" pos="0 0 0.1038">
                  <inertial pos="0 0 0.05" mass="0.463" diaginertia="0.00043 0.00043 0.00023"/>
                  <joint name="j6" axis="0 1 0" range="-2.0071 2.0071" armature="0.02"/>
                  <geom name="wrist_2_g" type="capsule" fromto="0 0 0.045 0 0 0.075" size="0.035"/>
                  <body name="hand" pos="0 0 0.1038">
                    <inertial pos="0 0 0.08" mass="0.99" diaginertia="0.00345 0.00345 0.00058"/>
                    <joint name="j7" axis="0 0 1" range="-6.2832 6.2832" armature="0.02"/>
                    <geom name="hand_g" type="capsule" fromto="0 0 0.035 0 0 0.11" size="0.045"/>
                    <geom name="finger_1" type="capsule" fromto="0.03 0 0.11 0.03 0 0.15" size="0.011" material="jaco_dark" contype="0" conaffinity="0"/>
                    <geom name="finger_2" type="capsule" fromto="-0.015 0.026 0.11 -0.015 0.026 0.15" size="0.011" material="jaco_dark" contype="0" conaffinity="0"/>
                    <geom name="finger_3" type="capsule" fromto="-0.015 -0.026 0.11 -0.015 -0.026 0.15" size="0.011" material="jaco_dark" contype="0" conaffinity="0"/>
                    <!-- End effector: hand centre; its z axis is the direction the hand points. -->
                    <site name="ee" pos="0 0 0.16" size="0.012" rgba="1 0.4 0 0.6"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
