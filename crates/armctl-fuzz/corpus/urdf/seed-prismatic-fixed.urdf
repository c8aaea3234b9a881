<?xml version="1.0"?>
<robot name="slide">
  <link name="world"/>
  <link name="carriage">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
  </link>
  <link name="flange">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="world"/><child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="carriage"/><child link="flange"/>
    <origin xyz="0 0 0.1" rpy="3.14159 0 0"/>
  </joint>
</robot>
