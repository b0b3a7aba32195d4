<!-- A bottle, axis along the hand's x axis, enclosed by an invisible collision capsule. -->
<mujoco>
  <geom name="bottle_visual" type="cylinder" fromto="-0.08 0 0.17 0.08 0 0.17" size="0.032" material="payload" contype="0" conaffinity="0"/>
  <geom name="bottle" type="capsule" fromto="-0.05 0 0.17 0.05 0 0.17" size="0.033" group="3" rgba="0 0 0 0"/>
</mujoco>
