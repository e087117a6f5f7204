<mujoco>
  <worldbody>
    <thing name="x"/>
  </worldbody>
</mujoco>
