<mujoco>
  <worldbody>
    <body name="a">
      <geom type="capsule" size="0.1"
  </worldbody>
</mujoco>
