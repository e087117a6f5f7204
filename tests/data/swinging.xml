<!-- an undamped pendulum on a hinge of its root body: it never comes to rest -->
<mujoco model="swinging">
  <compiler angle="radian"/>
  <worldbody>
    <body name="pivot" pos="0 0 1">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" mass="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="swing" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
