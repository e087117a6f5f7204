<mujoco>
  <worldbody>
    <body pos="0 0 1">
      <geom type="box" size=".1 .1 .1"/>
      <body pos="0 0 .2">
        <freejoint/>
        <geom type="sphere" size=".05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
