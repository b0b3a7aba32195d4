<!-- Defaults, materials and actuators of the stylecost arm; included at the top level of a scene. -->
<mujoco>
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
  <keyframe>
    <!-- A comfortable posture in front of the robot, used to seed inverse kinematics. -->
    <key name="home" qpos="0 0.6 0 1.6 0 0.9 0"/>
  </keyframe>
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
</mujoco>
