<robot name="tree">
  <link name="root"><inertial><mass value="3"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="left"><inertial><origin xyz="0 0.2 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="right"><inertial><origin xyz="0 -0.2 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip"/>
  <joint name="l" type="continuous"><parent link="root"/><child link="left"/><axis xyz="0 1 0"/></joint>
  <joint name="r" type="revolute"><parent link="root"/><child link="right"/><axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="5" velocity="5"/></joint>
  <joint name="t" type="fixed"><parent link="left"/><child link="tip"/><origin xyz="0 0.4 0"/></joint>
</robot>
