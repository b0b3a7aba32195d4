<mujoco>
  <compiler autolimits="true"/>
  <worldbody>
    <body name="link">
      <joint name="j" type="hinge" range="-1 1"/>
      <geom name="boxy" type="box" size="0.1 0.1 0.1"/>
      <site name="ee"/>
    </body>
  </worldbody>
</mujoco>
