<!-- a robot without actuators beside a free box with a hinged lid: sigel adds motors to the
     robot's hinges only (robot.torso names the robot), not to the lid of the box -->
<mujoco model="robot and lidded box">
  <compiler angle="radian"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="box" pos="1 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="0.5"/>
      <body name="lid" pos="0 -0.1 0.1">
        <joint name="lid" type="hinge" axis="1 0 0" limited="true" range="0 1.5"/>
        <geom type="box" pos="0 0.1 0.005" size="0.1 0.1 0.005" mass="0.05"/>
      </body>
    </body>
    <body name="robot" pos="0 0 0.1">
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
