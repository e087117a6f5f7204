<!-- too little MuJoCo stack for one step: MuJoCo raises an error, which must not end the process -->
<mujoco model="tiny_stack">
  <size nstack="200"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="1"/>
      <body name="arm" pos="0.1 0 0">
        <joint name="j" type="hinge" axis="0 1 0"/>
        <geom type="box" pos="0.1 0 0" size="0.1 0.01 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
