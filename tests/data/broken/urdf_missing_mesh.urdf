<?xml version="1.0"?>
<robot name="missing_mesh">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="package://nowhere/meshes/no_such_base.stl"/></geometry></collision>
  </link>
</robot>
