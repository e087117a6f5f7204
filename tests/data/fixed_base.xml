<!-- a robot whose root body has no joint: welded to the world, so sigel gives it a free joint and
     lifts it clear of the floor -->
<mujoco model="fixed_base">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="chassis" pos="0 0 0">
      <geom type="box" size="0.15 0.1 0.03" mass="1"/>
      <body name="left" pos="0 0.1 0">
        <joint name="left" type="hinge" axis="0 1 0" range="-1 1"/>
        <geom type="box" pos="0 0.02 -0.05" size="0.02 0.02 0.05" mass="0.1"/>
      </body>
      <body name="right" pos="0 -0.1 0">
        <joint name="right" type="hinge" axis="0 1 0" range="-1 1"/>
        <geom type="box" pos="0 -0.02 -0.05" size="0.02 0.02 0.05" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="left" gear="2" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="right" gear="2" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
