<!-- For tests/sim/gait_test.cc: a torso with a branching limb (a hub whose two jointed children
     are limbs of their own), a slide-jointed limb, a limb driven through a fixed tendon, and a
     jointless antenna that is no limb. -->
<mujoco model="gait_limbs">
  <compiler autolimits="true"/>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <body name="torso" pos="0 0 0.12">
      <freejoint/>
      <geom type="box" size="0.15 0.1 0.04" mass="2"/>
      <body name="hub" pos="0.15 0 0">
        <joint name="hub_yaw" type="hinge" axis="0 0 1" range="-30 30"/>
        <geom type="sphere" size="0.02" mass="0.1"/>
        <body name="toe_a" pos="0.03 0.05 0">
          <joint name="a" type="hinge" axis="0 1 0" range="-40 40"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.015" mass="0.1"/>
        </body>
        <body name="toe_b" pos="0.03 -0.05 0">
          <joint name="b" type="hinge" axis="0 1 0" range="-40 40"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.015" mass="0.1"/>
        </body>
      </body>
      <body name="slider" pos="-0.15 0.06 0">
        <joint name="piston" type="slide" axis="0 0 1" range="-0.03 0.03"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.015" mass="0.1"/>
      </body>
      <body name="tendon_leg" pos="-0.15 -0.06 0">
        <joint name="tl" type="hinge" axis="0 1 0" range="-40 40"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.1" size="0.015" mass="0.1"/>
      </body>
      <body name="antenna" pos="0 0 0.06">
        <geom type="sphere" size="0.01" mass="0.01"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="tl_tendon">
      <joint joint="tl" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <motor name="hub_yaw" joint="hub_yaw" gear="2" ctrlrange="-1 1"/>
    <motor name="a" joint="a" gear="2" ctrlrange="-1 1"/>
    <motor name="b" joint="b" gear="2" ctrlrange="-1 1"/>
    <motor name="piston" joint="piston" gear="14" ctrlrange="-1 1"/>
    <motor name="tl_motor" tendon="tl_tendon" gear="0.5" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
