<!-- Universal Robots UR5e (6-DOF), for stylecost: kinematics from Universal Robots' published DH
     parameters for the UR5e ("DH parameters for calculations of kinematics and dynamics"):
       d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 (m),
       alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2.
     Laid out as links with lateral offsets (0.138 - 0.131 + 0.1263 = d4). q = 0 is UR's zero
     pose: the arm stretched out horizontally along +x.
     Limits from the UR5e technical specifications: +/-360 deg on every joint, the elbow
     restricted here to +/-180 deg (beyond it the forearm passes through the upper arm); torque
     150 N m (base, shoulder, elbow) and 28 N m (wrists). Masses from the same DH page (3.761,
     8.058, 2.846, 1.37, 1.3, 0.365 kg), inertias of cylinders of the links' size.
     A simple two-finger tool on the flange (0.12 m to the fingertip centre) holds the payload.
     Collision shapes: capsules around each link's housing (not UR's meshes). Angles in radians. -->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler"/>
  <default>
    <default class="ur5e">
      <joint type="hinge" limited="true" damping="1.0" armature="0.1"/>
      <geom material="ur_grey" condim="3" contype="1" conaffinity="1"/>
      <motor ctrllimited="true"/>
      <default class="ur5e_wrist">
        <joint armature="0.05"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="ur_grey" rgba="0.72 0.74 0.76 1"/>
    <material name="ur_blue" rgba="0.33 0.55 0.78 1"/>
    <material name="ur_dark" rgba="0.16 0.16 0.18 1"/>
  </asset>
  <actuator>
    <motor name="m1" joint="shoulder_pan" ctrlrange="-150 150" class="ur5e"/>
    <motor name="m2" joint="shoulder_lift" ctrlrange="-150 150" class="ur5e"/>
    <motor name="m3" joint="elbow" ctrlrange="-150 150" class="ur5e"/>
    <motor name="m4" joint="wrist_1" ctrlrange="-28 28" class="ur5e"/>
    <motor name="m5" joint="wrist_2" ctrlrange="-28 28" class="ur5e"/>
    <motor name="m6" joint="wrist_3" ctrlrange="-28 28" class="ur5e"/>
  </actuator>
  <worldbody>
    <body name="base" childclass="ur5e">
      <inertial pos="0 0 0.04" mass="4.0" diaginertia="0.0061 0.0061 0.0056"/>
      <geom name="base_g" type="cylinder" pos="0 0 0.045" size="0.075 0.045" material="ur_dark"/>
      <body name="shoulder_link" pos="0 0 0.1625">
        <inertial pos="0 0 0" mass="3.761" diaginertia="0.0102 0.0102 0.0067"/>
        <joint name="shoulder_pan" axis="0 0 1" range="-6.2832 6.2832"/>
        <geom name="shoulder_g" type="capsule" fromto="0 0 -0.06 0 0 0.0" size="0.065" material="ur_blue"/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="0.70710678 0 0.70710678 0">
          <inertial pos="0 0 0.2125" mass="8.058" diaginertia="0.1339 0.1339 0.0151"/>
          <joint name="shoulder_lift" axis="0 1 0" range="-6.2832 6.2832"/>
          <geom name="upper_arm_g" type="capsule" fromto="0 0 0.0 0 0 0.425" size="0.06"/>
          <body name="forearm_link" pos="0 -0.131 0.425">
            <inertial pos="0 0 0.196" mass="2.846" diaginertia="0.0312 0.0312 0.004"/>
            <joint name="elbow" axis="0 1 0" range="-3.1416 3.1416"/>
            <geom name="forearm_g" type="capsule" fromto="0 0 0.0 0 0 0.3922" size="0.05"/>
            <body name="wrist_1_link" pos="0 0 0.3922" quat="0.70710678 0 0.70710678 0">
              <inertial pos="0 0.127 0" mass="1.37" diaginertia="0.0022 0.0022 0.0022"/>
              <joint name="wrist_1" axis="0 1 0" range="-6.2832 6.2832" class="ur5e_wrist"/>
              <geom name="wrist_1_g" type="capsule" fromto="0 0.0 0 0 0.09 0" size="0.045" material="ur_blue"/>
              <body name="wrist_2_link" pos="0 0.1263 0">
                <inertial pos="0 0 0.1" mass="1.3" diaginertia="0.0021 0.0021 0.0021"/>
                <joint name="wrist_2" axis="0 0 1" range="-6.2832 6.2832" class="ur5e_wrist"/>
                <geom name="wrist_2_g" type="capsule" fromto="0 0 0.0 0 0 0.06" size="0.045" material="ur_blue"/>
                <body name="wrist_3_link" pos="0 0 0.0997">
                  <inertial pos="0 0.0771 0" mass="0.365" diaginertia="0.0003 0.0003 0.0003"/>
                  <joint name="wrist_3" axis="0 1 0" range="-6.2832 6.2832" class="ur5e_wrist"/>
                  <geom name="wrist_3_g" type="capsule" fromto="0 0.03 0 0 0.08 0" size="0.04"/>
                  <!-- The tool on the flange (d6 = 0.0996 along wrist_3's y); its z: where it points. -->
                  <body name="tool" pos="0 0.0996 0" quat="0.70710678 -0.70710678 0 0">
                    <inertial pos="0 0 0.05" mass="0.6" diaginertia="0.0008 0.0008 0.0004"/>
                    <geom name="tool_g" type="capsule" fromto="0 0 0.02 0 0 0.085" size="0.04" material="ur_dark"/>
                    <geom name="finger_left" type="box" pos="0 0.014 0.105" size="0.011 0.008 0.02" material="ur_dark" contype="0" conaffinity="0"/>
                    <geom name="finger_right" type="box" pos="0 -0.014 0.105" size="0.011 0.008 0.02" material="ur_dark" contype="0" conaffinity="0"/>
                    <site name="ee" pos="0 0 0.12" size="0.012" rgba="1 0.4 0 0.6"/>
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
