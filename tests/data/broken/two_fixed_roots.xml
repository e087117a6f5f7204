<mujoco>
  <worldbody>
    <body pos="0 0 1">
      <joint name="a" type="hinge"/>
      <geom type="box" size=".1 .1 .1"/>
    </body>
    <body pos="1 0 1">
      <joint name="b" type="hinge"/>
      <geom type="box" size=".1 .1 .1"/>
    </body>
  </worldbody>
</mujoco>
