<mujoco>
  <worldbody>
    <body>
</mujoco>
