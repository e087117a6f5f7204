<mujoco>
  <worldbody>
    <body pos="0 0 1">
      <freejoint/>
      <geom type="pyramid" size=".1"/>
    </body>
  </worldbody>
</mujoco>
