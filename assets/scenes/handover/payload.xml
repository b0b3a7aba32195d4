<!-- A bottle, axis along the hand's x axis, enclosed for collisions by three invisible spheres
     along its axis (radius sqrt(0.033^2 + 0.025^2) m covers a 0.033 m capsule between them).
     Spheres, not one capsule: with the hand pointing down the capsule lies parallel to the
     table, its distance to the table switches between its two ends with a kink, and Ipopt
     cycled across that kink under the sad costs; each sphere's distance is smooth. -->
<!-- Frame: the end effector (the hand centre), z where the hand points. -->
<mujoco>
  <geom name="bottle_visual" type="cylinder" fromto="-0.08 0 0.01 0.08 0 0.01" size="0.032" material="payload" contype="0" conaffinity="0"/>
  <geom name="bottle_a" type="sphere" pos="-0.05 0 0.01" size="0.0414" group="3" rgba="0 0 0 0"/>
  <geom name="bottle_b" type="sphere" pos="0 0 0.01" size="0.0414" group="3" rgba="0 0 0 0"/>
  <geom name="bottle_c" type="sphere" pos="0.05 0 0.01" size="0.0414" group="3" rgba="0 0 0 0"/>
</mujoco>
