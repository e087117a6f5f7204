<mujoco>
  <worldbody>
    <body pos="0 0 1">
      <freejoint/>
    </body>
  </worldbody>
</mujoco>
