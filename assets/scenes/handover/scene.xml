<!-- Handover: hand a bottle to a person standing at the far side of the table. -->
<mujoco model="handover">
  <include file="../assets.xml"/>
  <worldbody>
    <include file="../common.xml"/>
    <!-- Human proxy, facing -x, 1.75 m tall. -->
    <geom name="person_legs" type="capsule" fromto="1.40 -0.15 0.05 1.40 -0.15 0.85" size="0.13" material="person"/>
    <geom name="person_torso" type="capsule" fromto="1.40 -0.15 0.95 1.40 -0.15 1.40" size="0.17" material="person"/>
    <geom name="person_head" type="sphere" pos="1.40 -0.15 1.63" size="0.11" material="person"/>
    <geom name="person_upper_arm" type="capsule" fromto="1.38 -0.36 1.42 1.28 -0.40 1.12" size="0.045" material="person"/>
    <geom name="person_forearm" type="capsule" fromto="1.28 -0.40 1.12 1.05 -0.33 1.05" size="0.04" material="person"/>
    <geom name="person_hand" type="sphere" pos="1.01 -0.32 1.05" size="0.045" material="person"/>
    <!-- Stimulus camera: the arm and the person, from the side of the table. -->
    <body name="front_target" pos="0.6 -0.1 1.05"/>
    <camera name="front" pos="0.75 1.9 1.6" mode="targetbody" target="front_target" fovy="45"/>
    <!-- The robot stands here (the table top); the payload is held at its end effector
         (frame: z where the hand points). -->
    <body name="robot_mount" pos="0 0 0.75"/>
    <body name="payload">
      <include file="payload.xml"/>
    </body>
  </worldbody>
</mujoco>
