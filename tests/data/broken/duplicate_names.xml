<mujoco>
  <worldbody>
    <body name="a" pos="0 0 1">
      <freejoint/>
      <geom type="box" size=".1 .1 .1"/>
      <body name="a">
        <joint name="j" type="hinge"/>
        <geom type="sphere" size=".05"/>
      </body>
    </body>
  </worldbody>
</mujoco>
