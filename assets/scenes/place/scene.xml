<!-- Place: put a box into the upper compartment of a cabinet standing on the table. -->
<mujoco model="place">
  <include file="../assets.xml"/>
  <worldbody>
    <include file="../common.xml"/>
    <!-- Cabinet: opening faces -x (the robot); compartment x 0.66..0.94, y -0.42..0.02, z 1.00..1.32. -->
    <geom name="cabinet_back" type="box" pos="0.96 -0.2 1.035" size="0.02 0.24 0.285" material="cabinet"/>
    <geom name="cabinet_left" type="box" pos="0.80 0.04 1.035" size="0.16 0.02 0.285" material="cabinet"/>
    <geom name="cabinet_right" type="box" pos="0.80 -0.44 1.035" size="0.16 0.02 0.285" material="cabinet"/>
    <geom name="cabinet_shelf" type="box" pos="0.80 -0.2 0.99" size="0.16 0.22 0.01" material="cabinet"/>
    <geom name="cabinet_top" type="box" pos="0.80 -0.2 1.31" size="0.16 0.22 0.01" material="cabinet"/>
    <!-- Stimulus camera: the arm and the cabinet opening, from behind the robot on its left. -->
    <body name="front_target" pos="0.4 -0.12 1.02"/>
    <camera name="front" pos="-0.55 1.35 1.75" mode="targetbody" target="front_target" fovy="45"/>
    <!-- The robot stands here (the table top); the payload is held at its end effector
         (frame: z where the hand points). -->
    <body name="robot_mount" pos="0 0 0.75"/>
    <body name="payload">
      <include file="payload.xml"/>
    </body>
  </worldbody>
</mujoco>
