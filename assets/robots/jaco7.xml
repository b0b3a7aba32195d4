<!-- stylecost 7-DOF arm: kinematics of the Kinova Jaco 2 7-DOF spherical-wrist arm
     (j2s7s300), link lengths from Kinova's published DH table:
       D1 = 0.2755 (base to shoulder), D2 + D3 = 0.4100 (shoulder to elbow),
       e2 = 0.0098 (elbow lateral offset), D4 + D5 = 0.3111 (elbow to wrist),
       D6 = 0.1038 (wrist to joint 7), D7 = 0.1600 (joint 7 to hand centre).
     Angles: q = 0 is the arm straight up (Kinova's 180 deg for joints 2, 4, 6).
     Units: metres, kilograms, radians, newton-metres. Frames: z up.
     Included by a scene inside <worldbody>; each scene directory provides
     payload.xml (what the hand carries), included inside the hand body. -->
<mujoco>
  <body name="base" pos="0 0 0.75" childclass="jaco">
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
                  <include file="payload.xml"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
