<!-- Franka Emika Panda (7-DOF), for stylecost: kinematics from Franka's published modified DH
     parameters (Franka Control Interface documentation, "Robot and interface specifications"):
       joint  a (m)    d (m)   alpha (rad)
         1    0        0.333    0
         2    0        0       -pi/2
         3    0        0.316    pi/2
         4    0.0825   0        pi/2
         5   -0.0825   0.384   -pi/2
         6    0        0        pi/2
         7    0.088    0        pi/2
       flange: d = 0.107; Franka Hand: -pi/4 about the flange's z, TCP 0.1034 beyond the flange.
     Joint limits (rad) and torque limits (N m) from the same document: joint 4 is always bent
     (-3.0718 to -0.0698), joint 6 nearly one-sided (-0.0175 to 3.7525); 87 N m (1-4), 12 N m
     (5-7). Masses after Gaz et al. 2019 (RA-L, "Dynamic identification of the Franka Emika
     Panda"), rounded; inertias of solid cylinders of the links' size.
     Collision shapes: capsules that enclose each link's housing (not Franka's meshes), 1-2 cm
     larger than the metal; the fingers are visual only, as on the other shipped arms.
     Angles in radians; frames: each body frame is Franka's DH frame of that joint. -->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler"/>
  <default>
    <default class="panda">
      <joint type="hinge" limited="true" damping="1.0" armature="0.1"/>
      <geom material="panda_white" condim="3" contype="1" conaffinity="1"/>
      <motor ctrllimited="true"/>
      <default class="panda_wrist">
        <joint armature="0.05"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="panda_white" rgba="0.92 0.92 0.90 1"/>
    <material name="panda_dark" rgba="0.18 0.18 0.20 1"/>
  </asset>
  <actuator>
    <motor name="m1" joint="joint1" ctrlrange="-87 87" class="panda"/>
    <motor name="m2" joint="joint2" ctrlrange="-87 87" class="panda"/>
    <motor name="m3" joint="joint3" ctrlrange="-87 87" class="panda"/>
    <motor name="m4" joint="joint4" ctrlrange="-87 87" class="panda"/>
    <motor name="m5" joint="joint5" ctrlrange="-12 12" class="panda"/>
    <motor name="m6" joint="joint6" ctrlrange="-12 12" class="panda"/>
    <motor name="m7" joint="joint7" ctrlrange="-12 12" class="panda"/>
  </actuator>
  <worldbody>
    <body name="link0" childclass="panda">
      <inertial pos="-0.04 0 0.06" mass="0.63" diaginertia="0.004 0.004 0.004"/>
      <geom name="link0_g" type="cylinder" pos="-0.02 0 0.07" size="0.08 0.07" material="panda_dark"/>
      <body name="link1" pos="0 0 0.333">
        <inertial pos="0 -0.03 -0.07" mass="2.74" diaginertia="0.019 0.019 0.005"/>
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom name="link1_g" type="capsule" fromto="0 0 -0.19 0 0 -0.06" size="0.065"/>
        <geom name="link1_top_g" type="capsule" fromto="0 -0.05 0 0 0.05 0" size="0.065"/>
        <body name="link2" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="0 -0.07 0.03" mass="2.74" diaginertia="0.019 0.005 0.019"/>
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom name="link2_g" type="capsule" fromto="0 -0.04 0 0 -0.20 0" size="0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.04 0.02 -0.07" mass="2.38" diaginertia="0.012 0.012 0.004"/>
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom name="link3_g" type="capsule" fromto="0 0 -0.15 0 0 -0.06" size="0.06"/>
            <geom name="link3_elbow_g" type="capsule" fromto="0.0 0 0 0.0825 0 0" size="0.06"/>
            <body name="link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.05 0.05 0.03" mass="2.38" diaginertia="0.012 0.004 0.012"/>
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom name="link4_g" type="capsule" fromto="0 0 0 -0.0825 0.10 0" size="0.055"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="0 0.04 -0.11" mass="2.74" diaginertia="0.03 0.028 0.006"/>
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973" class="panda_wrist"/>
                <geom name="link5_g" type="capsule" fromto="0 0 -0.26 0 0 -0.12" size="0.06"/>
                <geom name="link5_wrist_g" type="capsule" fromto="0 0.08 -0.14 0 0.075 -0.05" size="0.04"/>
                <body name="link6" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.06 -0.01 0.01" mass="1.55" diaginertia="0.004 0.006 0.005"/>
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525" class="panda_wrist"/>
                  <geom name="link6_g" type="capsule" fromto="0 0 -0.02 0.088 0 0" size="0.055"/>
                  <body name="link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0 0 0.08" mass="1.27" diaginertia="0.004 0.004 0.002"/>
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973" class="panda_wrist"/>
                    <geom name="link7_g" type="capsule" fromto="0 0 -0.01 0 0 0.07" size="0.05" material="panda_dark"/>
                    <!-- Franka Hand on the flange: -pi/4 about z; the fingers close along its y. -->
                    <body name="hand" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <inertial pos="0 0 0.03" mass="0.73" diaginertia="0.002 0.0005 0.002"/>
                      <geom name="hand_g" type="capsule" fromto="0 -0.075 0.035 0 0.075 0.035" size="0.035"/>
                      <geom name="finger_left" type="box" pos="0 0.012 0.08" size="0.01 0.008 0.025" material="panda_dark" contype="0" conaffinity="0"/>
                      <geom name="finger_right" type="box" pos="0 -0.012 0.08" size="0.01 0.008 0.025" material="panda_dark" contype="0" conaffinity="0"/>
                      <!-- TCP between the fingertips; z: where the hand points, x: across the fingers' faces. -->
                      <site name="ee" pos="0 0 0.1034" size="0.012" rgba="1 0.4 0 0.6"/>
                    </body>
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
