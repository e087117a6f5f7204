<mujoco>
  <!-- included by unsimulable_included_nan.xml: a site of size nan -->
  <site name="marker" pos="0 0 1" size="nan"/>
</mujoco>
