<mujoco model="unsimulable">
  <!-- an infinite control range: MOVE commands inf (docs/bad-inputs.md#models-and-writes) -->
  <option/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="torso" pos="0 0 0.5"><freejoint/><geom type="box" size="0.2 0.1 0.05"/>
      <body name="leg" pos="0.2 0 0"><joint name="hip" axis="0 1 0" limited="true" range="-1 1"/>
        <geom name="shin" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.03"/></body></body>
  </worldbody>
  <actuator><motor name="drive" joint="hip" ctrllimited="true" ctrlrange="-inf inf"/></actuator>
</mujoco>
