<!-- The paper's caterpillar (section 4, Fig. 2b): four links on three rotational joints in a row.
     The head is a cube, the tail ends in a half cylinder (a box with a cylinder capping its end);
     head and tail meet the two identical inner links at horizontal joints (they bend the body up
     and down), and the inner links meet at a vertical joint (it bends the body sideways). The head
     is the torso. Lying on the ground it rests under zero torque. -->
<mujoco model="caterpillar">
  <compiler angle="degree"/>
  <option timestep="0.002" cone="elliptic" impratio="10"/>
  <default>
    <joint type="hinge" limited="true" damping="0.05" armature="0.005"/>
    <geom condim="3" friction="1.2 0.02 0.001" rgba="0.8 0.55 0.2 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="2"/>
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
    <body name="head" pos="0 0 0.051">
      <freejoint name="root"/>
      <geom name="head" type="box" size="0.05 0.05 0.05" mass="0.5" rgba="0.3 0.4 0.7 1"/>
      <body name="middle1" pos="-0.05 0 -0.02">
        <joint name="head_joint" axis="0 1 0" range="-60 60"/>
        <geom name="middle1" type="box" pos="-0.06 0 0" size="0.06 0.04 0.03" mass="0.3"/>
        <body name="middle2" pos="-0.12 0 0">
          <joint name="middle_joint" axis="0 0 1" range="-60 60"/>
          <geom name="middle2" type="box" pos="-0.06 0 0" size="0.06 0.04 0.03" mass="0.3"/>
          <body name="tail" pos="-0.12 0 0">
            <joint name="tail_joint" axis="0 1 0" range="-60 60"/>
            <geom name="tail" type="box" pos="-0.04 0 0" size="0.04 0.04 0.03" mass="0.2"/>
            <geom name="tail_end" type="cylinder" pos="-0.08 0 0" euler="90 0 0" size="0.03 0.04" mass="0.05"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="head_joint" joint="head_joint"/>
    <motor name="middle_joint" joint="middle_joint"/>
    <motor name="tail_joint" joint="tail_joint"/>
  </actuator>
</mujoco>
