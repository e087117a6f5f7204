<!-- a robot whose keyframe "home" places it in the air and bends its joint: the start pose, from
     which it settles on the floor; "crouch" is another pose -->
<mujoco model="keyframe_home">
  <compiler angle="radian"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="body" pos="0 0 0.05">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" mass="1"/>
      <body name="flap" pos="0.1 0 0">
        <joint name="flap" type="hinge" axis="0 1 0" limited="true" range="-1 1"/>
        <geom type="box" pos="0.05 0 0" size="0.05 0.05 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0.3 1 0 0 0 0.5"/>
    <key name="crouch" qpos="0 0 0.2 1 0 0 0 -0.5"/>
  </keyframe>
  <actuator>
    <motor joint="flap" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
