<!-- a planar walker (no model name: sigel calls it by its file name): its root body moves on its
     own slide x, slide z and hinge y joints, as Gymnasium's and dm_control's planar robots do -->
<mujoco>
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1"/>
    <body name="torso" pos="0 0 0.3">
      <joint name="rootx" type="slide" axis="1 0 0"/>
      <joint name="rootz" type="slide" axis="0 0 1"/>
      <joint name="rooty" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="-0.2 0 0 0.2 0 0" size="0.04" mass="2"/>
      <body name="back_leg" pos="-0.2 0 0">
        <joint name="back_hip" type="hinge" axis="0 1 0" range="-0.8 0.8" stiffness="20" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.03" mass="0.3"/>
      </body>
      <body name="front_leg" pos="0.2 0 0">
        <joint name="front_hip" type="hinge" axis="0 1 0" range="-0.8 0.8" stiffness="20" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.03" mass="0.3"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="back_hip" gear="5" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="front_hip" gear="5" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
