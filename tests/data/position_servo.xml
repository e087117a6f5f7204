<!-- one hinge driven by a position actuator (MOVE sets the target angle) and one by a motor -->
<mujoco model="position_servo">
  <compiler angle="radian"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.05">
      <freejoint/>
      <geom type="box" size="0.2 0.2 0.05" mass="5"/>
      <body name="arm" pos="0 0 0.05">
        <joint name="servo" type="hinge" axis="0 0 1" limited="true" range="-1 1" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0.02 0.15 0 0.02" size="0.01" mass="0.05"/>
      </body>
      <body name="flag" pos="-0.12 -0.12 0.05">
        <joint name="free_spin" type="hinge" axis="0 0 1" damping="0.01"/>
        <geom type="capsule" fromto="0 0 0.02 -0.05 0 0.02" size="0.01" mass="0.02"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="servo" joint="servo" kp="5" ctrllimited="true" ctrlrange="-0.8 0.8"/>
    <motor name="spin" joint="free_spin" gear="0.01" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
