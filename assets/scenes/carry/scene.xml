<!-- Carry: move a cup across the table, around a vase standing in the middle. -->
<mujoco model="carry">
  <include file="../assets.xml"/>
  <worldbody>
    <include file="../common.xml"/>
    <geom name="vase" type="cylinder" pos="0.52 0 0.93" size="0.07 0.18" material="obstacle"/>
    <!-- Stimulus camera: the arm, the cup's path and the vase, from the front right. -->
    <body name="front_target" pos="0.32 0 1.0"/>
    <camera name="front" pos="1.75 1.05 1.6" mode="targetbody" target="front_target" fovy="42"/>
    <!-- The robot stands here (the table top); the payload is held at its end effector
         (frame: z where the hand points). -->
    <body name="robot_mount" pos="0 0 0.75"/>
    <body name="payload">
      <include file="payload.xml"/>
    </body>
  </worldbody>
</mujoco>
