<!-- keyframes, none called "home": the start is qpos0, and sigel names the keyframes as a hint -->
<mujoco model="named_keyframes">
  <compiler angle="radian"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="body" pos="0 0 0.1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" mass="1"/>
      <body name="flap" pos="0.1 0 0">
        <joint name="flap" type="hinge" axis="0 1 0" limited="true" range="-1 1"/>
        <geom type="box" pos="0.05 0 0" size="0.05 0.05 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <keyframe>
    <key name="lying" qpos="0 0 0.05 1 0 0 0 0"/>
    <key name="up" qpos="0 0 0.3 1 0 0 0 0.5"/>
  </keyframe>
</mujoco>
