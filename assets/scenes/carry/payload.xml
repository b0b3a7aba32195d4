<!-- The cup, held at the hand centre with its axis along the hand's x axis. Arm collision
     shapes are capsules or spheres (exact signed distance): the visible cylinder is enclosed by
     an invisible collision capsule (group 3). -->
<!-- Frame: the end effector (the hand centre), z where the hand points. -->
<mujoco>
  <geom name="cup_visual" type="cylinder" fromto="-0.05 0 0.01 0.05 0 0.01" size="0.04" material="payload" contype="0" conaffinity="0"/>
  <geom name="cup" type="capsule" fromto="-0.045 0 0.01 0.045 0 0.01" size="0.042" group="3" rgba="0 0 0 0"/>
</mujoco>
