<mujoco>
  <worldbody>
    <geom type="plane" size="5 5 .1"/>
  </worldbody>
</mujoco>
