<mujoco>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="left" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size=".1 .1 .1"/>
      <body pos="0.1 0 0">
        <joint name="a" type="hinge" axis="0 1 0"/>
        <geom type="box" pos="0.05 0 0" size=".05 .02 .02"/>
      </body>
    </body>
    <body name="right" pos="1 0 0.1">
      <freejoint/>
      <geom type="box" size=".1 .1 .1"/>
      <body pos="0.1 0 0">
        <joint name="b" type="hinge" axis="0 1 0"/>
        <geom type="box" pos="0.05 0 0" size=".05 .02 .02"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="a"/>
    <motor joint="b"/>
  </actuator>
</mujoco>
