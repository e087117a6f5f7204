<!-- a light link on an absurdly strong motor: the simulation diverges, never the process -->
<mujoco model="unstable">
  <option timestep="0.01"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="0.001"/>
      <body name="arm" pos="0.1 0 0">
        <joint name="j" type="hinge" axis="0 1 0"/>
        <geom type="box" pos="0.1 0 0" size="0.1 0.01 0.01" mass="0.000001"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j" gear="1e12" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
