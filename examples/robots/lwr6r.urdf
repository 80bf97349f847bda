<?xml version="1.0"?>
<!-- lwr6r: a lightweight 6R arm with a spherical wrist (axes 4, 5, 6 meet at the wrist
     centre, 0.39 m above the elbow), the robot of Exercise 2 of the Robotics II exam of
     21 Sep 2017.  Link lengths and masses are of the order of a 7-kg-payload
     lightweight arm (about 13 kg moving mass); inertias are those of solid cylinders.
     Joint order: 1 base yaw (z), 2 shoulder (y), 3 elbow (y), 4 forearm roll (z),
     5 wrist pitch (y), 6 flange roll (z).  End-effector frame: tool0. -->
<robot name="lwr6r">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.1"/><mass value="5.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0"/><mass value="3.9"/>
      <inertia ixx="0.0177775" ixy="0" ixz="0" iyy="0.0177775" iyz="0" izz="0.009555"/></inertial>
  </link>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.2"/><mass value="3.4"/>
      <inertia ixx="0.0483933" ixy="0" ixz="0" iyy="0.0483933" iyz="0" izz="0.00612"/></inertial>
  </link>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.1"/><mass value="2.4"/>
      <inertia ixx="0.009815" ixy="0" ixz="0" iyy="0.009815" iyz="0" izz="0.00363"/></inertial>
  </link>
  <link name="wrist1_link">
    <inertial><origin xyz="0 0 0.09"/><mass value="1.8"/>
      <inertia ixx="0.00654" ixy="0" ixz="0" iyy="0.00654" iyz="0" izz="0.00225"/></inertial>
  </link>
  <link name="wrist2_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="1"/>
      <inertia ixx="0.00133958" ixy="0" ixz="0" iyy="0.00133958" iyz="0" izz="0.0010125"/></inertial>
  </link>
  <link name="wrist3_link">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.35"/>
      <inertia ixx="0.00031745" ixy="0" ixz="0" iyy="0.00031745" iyz="0" izz="0.00028"/></inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.31" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="176" velocity="1.9"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="176" velocity="1.9"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="1.9"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="forearm_link"/><child link="wrist1_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="1.9"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="wrist1_link"/><child link="wrist2_link"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="30" velocity="1.9"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="wrist2_link"/><child link="wrist3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="30" velocity="1.9"/>
  </joint>
  <link name="tool0"/>
  <joint name="flange" type="fixed">
    <parent link="wrist3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
  </joint>
</robot>
