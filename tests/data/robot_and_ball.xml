<!-- two free bodies, as in dm_control's quadruped: the robot, which carries the actuated joint,
     is the torso, not the ball dropped above it -->
<mujoco model="robot and ball">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="ball" pos="1 0 0.5">
      <freejoint/>
      <geom type="sphere" size="0.1" mass="0.2"/>
    </body>
    <body name="robot" pos="0 0 0.06">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" mass="1"/>
      <body name="flap" pos="0.1 0 0">
        <joint name="flap" type="hinge" axis="0 1 0" range="-1 1"/>
        <geom type="box" pos="0.05 0 0" size="0.05 0.05 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="flap" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
