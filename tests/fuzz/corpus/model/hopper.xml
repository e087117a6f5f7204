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
  <!-- looks only (sigel render, MuJoCo's viewers): a sky, and a checkered floor in 0.25 m squares that
       shows how far the robot goes -->
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.1 0.15 0.25" width="256"
             height="1536"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.86 0.86 0.86" rgb2="0.7 0.7 0.7" width="256"
             height="256" mark="edge" markrgb="0.6 0.6 0.6"/>
    <material name="grid" texture="grid" texrepeat="2 2" texuniform="true" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="50 50 0.1" material="grid" rgba="1 1 1 1"/>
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
