<!-- Shared room: floor, light, and the table the arm is mounted on.
     World frame: z up, floor at z = 0, table top at z = 0.75 m, arm base at (0, 0, 0.75). -->
<mujoco>
  <light name="key" pos="0.6 -0.6 2.6" dir="-0.2 0.3 -1" directional="true" diffuse="0.7 0.7 0.7"/>
  <light name="fill" pos="-0.8 1.0 2.2" dir="0.3 -0.4 -1" directional="true" diffuse="0.3 0.3 0.3" castshadow="false"/>
  <geom name="floor" type="plane" size="3 3 0.1" material="floor" contype="0" conaffinity="0"/>
  <!-- The table top as drawn; for contacts and planning the table is solid down to the floor
       ("table", group 3: not drawn). The arm stands on the top and can never be under it, and
       a thin slab's distance flips its gradient at the slab's mid-plane: a capsule pushed
       into the 5 cm top is held there (the Panda's wrist at -8 cm, r + 2.5 cm, every restart). -->
  <geom name="table_top" type="box" pos="0.45 0 0.725" size="0.65 0.7 0.025" material="table" contype="0" conaffinity="0"/>
  <geom name="table" type="box" pos="0.45 0 0.375" size="0.65 0.7 0.375" group="3" rgba="0 0 0 0"/>
  <geom name="table_leg_1" type="box" pos="-0.15 0.65 0.35" size="0.03 0.03 0.35" material="table" contype="0" conaffinity="0"/>
  <geom name="table_leg_2" type="box" pos="-0.15 -0.65 0.35" size="0.03 0.03 0.35" material="table" contype="0" conaffinity="0"/>
  <geom name="table_leg_3" type="box" pos="1.05 0.65 0.35" size="0.03 0.03 0.35" material="table" contype="0" conaffinity="0"/>
  <geom name="table_leg_4" type="box" pos="1.05 -0.65 0.35" size="0.03 0.03 0.35" material="table" contype="0" conaffinity="0"/>
  <body name="look_target" pos="0.45 0 0.95"/>
  <!-- "side" frames the whole table; each scene adds a "front" camera framed for its task. -->
  <camera name="side" pos="0.45 -2.3 1.5" mode="targetbody" target="look_target" fovy="45"/>
</mujoco>
