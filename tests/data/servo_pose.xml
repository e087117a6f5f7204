<!-- two position servos: idle, they hold the start pose's angles ("home", no ctrl), or the
     keyframe's ctrl where it gives one ("reach") -->
<mujoco model="servo_pose">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="base" pos="0 0 0.05">
      <freejoint/>
      <geom type="box" size="0.2 0.2 0.05" mass="5"/>
      <body name="arm1" pos="0 0 0.05">
        <joint name="one" type="hinge" axis="0 0 1" range="-1 1" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0.02 0.15 0 0.02" size="0.01" mass="0.05"/>
      </body>
      <body name="arm2" pos="0 0 0.1">
        <joint name="two" type="hinge" axis="0 0 1" range="-1 1" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0.02 0.15 0 0.02" size="0.01" mass="0.05"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="one" joint="one" kp="5" ctrlrange="-0.8 0.8"/>
    <position name="two" joint="two" kp="5" ctrlrange="-0.8 0.8"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0.05 1 0 0 0 0.4 -0.3"/>
    <key name="reach" qpos="0 0 0.05 1 0 0 0 0.4 -0.3" ctrl="0.2 0.7"/>
  </keyframe>
</mujoco>
