<?xml version="1.0"?>
<!-- a four-legged URDF whose meshes are written as a ROS package path (package://mesh_robot/...),
     relative to the URDF in a sub-folder (parts/leg.obj), and as a stale folder (meshes/head.stl,
     which ships in assets/); the left and right feet are two different files both named foot.stl.
     The meshes are boxes written for these tests. -->
<robot name="mesh_robot">
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.008" iyy="0.016" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="package://mesh_robot/meshes/body.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://mesh_robot/meshes/body.stl"/></geometry></collision>
  </link>
  <link name="head">
    <inertial><mass value="0.3"/><inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="meshes/head.stl"/></geometry></collision>
  </link>
  <joint name="neck" type="fixed">
    <parent link="base"/><child link="head"/><origin xyz="0.19 0 0.03"/>
  </joint>
  <link name="front_left_leg">
    <inertial><origin xyz="0 0 -0.05"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.00005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><mesh filename="parts/leg.obj"/></geometry></collision>
    <collision><origin xyz="0 0 -0.11"/><geometry><mesh filename="package://mesh_robot/meshes/left/foot.stl"/></geometry></collision>
  </link>
  <joint name="front_left_hip" type="revolute">
    <parent link="base"/><child link="front_left_leg"/><origin xyz="0.12 0.13 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3" velocity="10"/>
  </joint>
  <link name="front_right_leg">
    <inertial><origin xyz="0 0 -0.05"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.00005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><mesh filename="parts/leg.obj"/></geometry></collision>
    <collision><origin xyz="0 0 -0.11"/><geometry><mesh filename="package://mesh_robot/meshes/right/foot.stl"/></geometry></collision>
  </link>
  <joint name="front_right_hip" type="revolute">
    <parent link="base"/><child link="front_right_leg"/><origin xyz="0.12 -0.13 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3" velocity="10"/>
  </joint>
  <link name="hind_left_leg">
    <inertial><origin xyz="0 0 -0.05"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.00005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><mesh filename="parts/leg.obj"/></geometry></collision>
    <collision><origin xyz="0 0 -0.11"/><geometry><mesh filename="package://mesh_robot/meshes/left/foot.stl"/></geometry></collision>
  </link>
  <joint name="hind_left_hip" type="revolute">
    <parent link="base"/><child link="hind_left_leg"/><origin xyz="-0.12 0.13 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3" velocity="10"/>
  </joint>
  <link name="hind_right_leg">
    <inertial><origin xyz="0 0 -0.05"/><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.00005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.05"/><geometry><mesh filename="parts/leg.obj"/></geometry></collision>
    <collision><origin xyz="0 0 -0.11"/><geometry><mesh filename="package://mesh_robot/meshes/right/foot.stl"/></geometry></collision>
  </link>
  <joint name="hind_right_hip" type="revolute">
    <parent link="base"/><child link="hind_right_leg"/><origin xyz="-0.12 -0.13 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3" velocity="10"/>
  </joint>
</robot>
