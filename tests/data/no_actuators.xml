<!-- a free-floating body with two hinges and no actuators: sigel adds a motor per hinge -->
<mujoco model="no_actuators">
  <compiler angle="radian"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="body" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" mass="1"/>
      <body name="flap1" pos="0.1 0 0">
        <joint name="flap1" type="hinge" axis="0 1 0" limited="true" range="-1 1"/>
        <geom type="box" pos="0.05 0 0" size="0.05 0.05 0.01" mass="0.1"/>
      </body>
      <body name="flap2" pos="-0.1 0 0">
        <joint name="flap2" type="hinge" axis="0 1 0" limited="true" range="-1 1"/>
        <geom type="box" pos="-0.05 0 0" size="0.05 0.05 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
