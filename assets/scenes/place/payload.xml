<!-- A small box held between the fingers, enclosed by an invisible collision capsule. -->
<!-- Frame: the end effector (the hand centre), z where the hand points. -->
<mujoco>
  <geom name="box_visual" type="box" pos="0 0 0.01" size="0.03 0.045 0.035" material="payload" contype="0" conaffinity="0"/>
  <geom name="box_payload" type="capsule" fromto="0 -0.02 0.01 0 0.02 0.01" size="0.047" group="3" rgba="0 0 0 0"/>
</mujoco>
