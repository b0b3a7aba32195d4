<!-- Carry: move a cup across the table, around a vase standing in the middle. -->
<mujoco model="carry">
  <include file="../../robots/jaco7_defaults.xml"/>
  <include file="../assets.xml"/>
  <worldbody>
    <include file="../common.xml"/>
    <geom name="vase" type="cylinder" pos="0.52 0 0.93" size="0.07 0.18" material="obstacle"/>
    <include file="../../robots/jaco7.xml"/>
  </worldbody>
</mujoco>
