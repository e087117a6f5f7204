<!-- The paper's four-legged robot (section 4): a flat torso with four identical legs at 90 degrees
     (the legs of the two- and three-legged robots): a shoulder swinging the leg horizontally
     (vertical axis), then knee and ankle moving it in the vertical plane (horizontal axes), disc
     feet. Passive joint springs hold the standing pose under zero torque; the motors (4 N m) can
     lift a leg and carry the body. Its stiff-leg variant (experiments 4 and 5) locks the joints of
     one leg: [robot] lock_joints = ["leg1_shoulder", "leg1_knee", "leg1_ankle"]. -->
<mujoco model="quadruped">
  <compiler angle="degree"/>
  <option timestep="0.002" cone="elliptic" impratio="10"/>
  <default>
    <joint type="hinge" limited="true" damping="0.1" stiffness="6" armature="0.005"/>
    <geom condim="3" friction="1.2 0.02 0.001" rgba="0.8 0.55 0.2 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="4"/>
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
    <body name="torso" pos="0 0 0.183">
      <freejoint name="root"/>
      <geom name="torso" type="box" size="0.15 0.15 0.03" mass="2.0" rgba="0.3 0.4 0.7 1"/>
      <body name="leg1_hip" pos="0.1500 0.1500 0" euler="0 0 45.0">
        <joint name="leg1_shoulder" axis="0 0 1" range="-40 40"/>
        <geom name="leg1_hip" type="capsule" fromto="0 0 0 0.05 0 0" size="0.018" mass="0.08"/>
        <body name="leg1_thigh" pos="0.05 0 0">
          <joint name="leg1_knee" axis="0 -1 0" range="-50 70"/>
          <geom name="leg1_thigh" type="capsule" fromto="0 0 0 0.12 0 0" size="0.018" mass="0.12"/>
          <body name="leg1_shin" pos="0.12 0 0">
            <joint name="leg1_ankle" axis="0 -1 0" range="-60 60"/>
            <geom name="leg1_shin" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.018" mass="0.12"/>
            <geom name="leg1_foot" type="cylinder" pos="0 0 -0.18" size="0.05 0.008" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="leg2_hip" pos="-0.1500 0.1500 0" euler="0 0 135.0">
        <joint name="leg2_shoulder" axis="0 0 1" range="-40 40"/>
        <geom name="leg2_hip" type="capsule" fromto="0 0 0 0.05 0 0" size="0.018" mass="0.08"/>
        <body name="leg2_thigh" pos="0.05 0 0">
          <joint name="leg2_knee" axis="0 -1 0" range="-50 70"/>
          <geom name="leg2_thigh" type="capsule" fromto="0 0 0 0.12 0 0" size="0.018" mass="0.12"/>
          <body name="leg2_shin" pos="0.12 0 0">
            <joint name="leg2_ankle" axis="0 -1 0" range="-60 60"/>
            <geom name="leg2_shin" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.018" mass="0.12"/>
            <geom name="leg2_foot" type="cylinder" pos="0 0 -0.18" size="0.05 0.008" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="leg3_hip" pos="-0.1500 -0.1500 0" euler="0 0 225.0">
        <joint name="leg3_shoulder" axis="0 0 1" range="-40 40"/>
        <geom name="leg3_hip" type="capsule" fromto="0 0 0 0.05 0 0" size="0.018" mass="0.08"/>
        <body name="leg3_thigh" pos="0.05 0 0">
          <joint name="leg3_knee" axis="0 -1 0" range="-50 70"/>
          <geom name="leg3_thigh" type="capsule" fromto="0 0 0 0.12 0 0" size="0.018" mass="0.12"/>
          <body name="leg3_shin" pos="0.12 0 0">
            <joint name="leg3_ankle" axis="0 -1 0" range="-60 60"/>
            <geom name="leg3_shin" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.018" mass="0.12"/>
            <geom name="leg3_foot" type="cylinder" pos="0 0 -0.18" size="0.05 0.008" mass="0.05"/>
          </body>
        </body>
      </body>
      <body name="leg4_hip" pos="0.1500 -0.1500 0" euler="0 0 315.0">
        <joint name="leg4_shoulder" axis="0 0 1" range="-40 40"/>
        <geom name="leg4_hip" type="capsule" fromto="0 0 0 0.05 0 0" size="0.018" mass="0.08"/>
        <body name="leg4_thigh" pos="0.05 0 0">
          <joint name="leg4_knee" axis="0 -1 0" range="-50 70"/>
          <geom name="leg4_thigh" type="capsule" fromto="0 0 0 0.12 0 0" size="0.018" mass="0.12"/>
          <body name="leg4_shin" pos="0.12 0 0">
            <joint name="leg4_ankle" axis="0 -1 0" range="-60 60"/>
            <geom name="leg4_shin" type="capsule" fromto="0 0 0 0 0 -0.16" size="0.018" mass="0.12"/>
            <geom name="leg4_foot" type="cylinder" pos="0 0 -0.18" size="0.05 0.008" mass="0.05"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="leg1_shoulder" joint="leg1_shoulder"/>
    <motor name="leg1_knee" joint="leg1_knee"/>
    <motor name="leg1_ankle" joint="leg1_ankle"/>
    <motor name="leg2_shoulder" joint="leg2_shoulder"/>
    <motor name="leg2_knee" joint="leg2_knee"/>
    <motor name="leg2_ankle" joint="leg2_ankle"/>
    <motor name="leg3_shoulder" joint="leg3_shoulder"/>
    <motor name="leg3_knee" joint="leg3_knee"/>
    <motor name="leg3_ankle" joint="leg3_ankle"/>
    <motor name="leg4_shoulder" joint="leg4_shoulder"/>
    <motor name="leg4_knee" joint="leg4_knee"/>
    <motor name="leg4_ankle" joint="leg4_ankle"/>
  </actuator>
</mujoco>
