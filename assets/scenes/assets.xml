<mujoco>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.86 0.89 0.93" rgb2="0.55 0.6 0.66" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.72 0.72 0.70" width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="6 6" reflectance="0.1"/>
    <material name="table" rgba="0.62 0.48 0.34 1"/>
    <material name="obstacle" rgba="0.75 0.30 0.25 1"/>
    <material name="cabinet" rgba="0.85 0.83 0.78 1"/>
    <material name="person" rgba="0.55 0.65 0.55 1"/>
    <material name="payload" rgba="0.95 0.85 0.30 1"/>
  </asset>
</mujoco>
