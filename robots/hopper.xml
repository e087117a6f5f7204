<!-- The paper's hopper (section 4, Fig. 2a): two links and one rotational joint. Two flat plates
     lie on the ground, hinged along a horizontal edge (like SIGEL's "twoBases"); swinging the
     second plate up and slapping it down makes the pair shuffle and hop. The first plate is the
     torso. Lying flat it rests under zero torque. -->
<mujoco model="hopper">
  <compiler angle="degree"/>
  <option timestep="0.002" cone="elliptic" impratio="10"/>
  <default>
    <joint type="hinge" limited="true" damping="0.05" armature="0.005"/>
    <geom condim="3" friction="1.2 0.02 0.001"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="3"/>
  </default>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="50 50 0.1" rgba="0.85 0.85 0.85 1"/>
    <body name="base1" pos="0 0 0.026">
      <freejoint name="root"/>
      <geom name="base1" type="box" size="0.1 0.1 0.025" mass="1" rgba="0.3 0.4 0.7 1"/>
      <body name="base2" pos="0.1 0 0.025">
        <joint name="hinge" axis="0 -1 0" range="-85 85"/>
        <geom name="base2" type="box" pos="0.1 0 -0.025" size="0.1 0.1 0.025" mass="0.8" rgba="0.8 0.55 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="hinge" joint="hinge"/>
  </actuator>
</mujoco>
