<mujoco>
  <worldbody>
    <body pos="0 0 1">
      <freejoint/>
      <geom type="box" size=".1 .1 .1"/>
      <body>
        <joint name="j" type="hinge" range="1 2 3"/>
        <geom type="sphere" size=".05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
