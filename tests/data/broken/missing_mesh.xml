<mujoco>
  <asset>
    <mesh name="leg" file="no_such_leg.stl"/>
  </asset>
  <worldbody>
    <body pos="0 0 1">
      <freejoint/>
      <geom type="mesh" mesh="leg"/>
    </body>
  </worldbody>
</mujoco>
