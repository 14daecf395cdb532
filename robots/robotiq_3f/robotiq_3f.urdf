<?xml version="1.0"?>
<!-- Robotiq 3-Finger Adaptive Gripper, written for telegrasp.
     Link and joint names, origins, axes and limits follow the ROS-Industrial articulated description
     (robotiq_3f_gripper_visualization, kinetic-devel) so that ROS data lines up.
     Physical finger A = finger_middle (the "thumb", fixed to the palm), B = finger_2, C = finger_1.
     Collision geometry: capsules (a cylinder in a <collision name="capsule...">, plus hemispherical
     caps, see robots/README.md) and boxes fitted to cover the upstream collision meshes; coverage and
     excess volume are measured in tests/model/collision_coverage_test.cpp and listed in robots/README.md.
     Base frame: palm. Units: m, rad. -->
<robot name="robotiq_3f">
  <link name="palm">
    <inertial><mass value="1.3"/><inertia ixx="0.006012" ixy="0.000079" ixz="-0.00024" iyy="0.012892" iyz="0" izz="0.002435"/></inertial>
    <collision name="box">
      <origin xyz="-0.00380 -0.00160 0.00000" rpy="0.00000 0.00000 0.00000"/>
      <geometry><box size="0.13370 0.10520 0.13060"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <link name="finger_1_link_0">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00470 0.00790 0.00000" rpy="0.00000 0.00000 0.00000"/>
      <geometry><box size="0.04360 0.04500 0.03120"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_1">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01955 -0.02240 -0.00000" rpy="0.00000 1.57080 2.65478"/>
      <geometry><cylinder radius="0.02460" length="0.06370"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_2">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01330 -0.00685 -0.00050" rpy="0.00000 1.57080 0.17914"/>
      <geometry><cylinder radius="0.02140" length="0.03760"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_3">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00980 0.00540 0.00000" rpy="0.00000 0.00000 -0.61450"/>
      <geometry><box size="0.02300 0.05610 0.03120"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_0">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00470 0.00790 0.00000" rpy="0.00000 0.00000 0.00000"/>
      <geometry><box size="0.04360 0.04500 0.03120"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_1">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01955 -0.02240 -0.00000" rpy="0.00000 1.57080 2.65478"/>
      <geometry><cylinder radius="0.02460" length="0.06370"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_2">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01330 -0.00685 -0.00050" rpy="0.00000 1.57080 0.17914"/>
      <geometry><cylinder radius="0.02140" length="0.03760"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_3">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00980 0.00540 0.00000" rpy="0.00000 0.00000 -0.61450"/>
      <geometry><box size="0.02300 0.05610 0.03120"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_0">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00470 0.00790 0.00000" rpy="0.00000 0.00000 0.00000"/>
      <geometry><box size="0.04360 0.04500 0.03120"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_1">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01955 -0.02240 -0.00000" rpy="0.00000 1.57080 2.65478"/>
      <geometry><cylinder radius="0.02460" length="0.06370"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_2">
    <inertial><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01330 -0.00685 -0.00050" rpy="0.00000 1.57080 0.17914"/>
      <geometry><cylinder radius="0.02140" length="0.03760"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_3">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00980 0.00540 0.00000" rpy="0.00000 0.00000 -0.61450"/>
      <geometry><box size="0.02300 0.05610 0.03120"/></geometry>
    </collision>
  </link>
  <joint name="palm_finger_1_joint" type="revolute">
    <parent link="palm"/><child link="finger_1_link_0"/>
    <origin xyz="-0.0455 0.0214 0.036" rpy="0 3.1416 -1.57"/><axis xyz="0 1 0"/>
    <limit lower="-0.1784" upper="0.192" effort="100" velocity="100"/>
  </joint>
  <joint name="palm_finger_2_joint" type="revolute">
    <parent link="palm"/><child link="finger_2_link_0"/>
    <origin xyz="-0.0455 0.0214 -0.036" rpy="0 3.1416 -1.57"/><axis xyz="0 1 0"/>
    <limit lower="-0.192" upper="0.1784" effort="100" velocity="100"/>
  </joint>
  <joint name="palm_finger_middle_joint" type="fixed">
    <parent link="palm"/><child link="finger_middle_link_0"/>
    <origin xyz="0.0455 0.0214 0" rpy="0 0 1.57"/>
  </joint>
  <joint name="palm_tool0" type="fixed">
    <parent link="palm"/><child link="tool0"/>
    <origin xyz="0 0.0875 0" rpy="0 0 1.5707"/>
  </joint>
  <joint name="finger_1_joint_1" type="revolute">
    <parent link="finger_1_link_0"/><child link="finger_1_link_1"/>
    <origin xyz="0.020 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0495" upper="1.2218" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_1_joint_2" type="revolute">
    <parent link="finger_1_link_1"/><child link="finger_1_link_2"/>
    <origin xyz="0.050 -0.028 0" rpy="0 0 -0.52"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5708" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_1_joint_3" type="revolute">
    <parent link="finger_1_link_2"/><child link="finger_1_link_3"/>
    <origin xyz="0.039 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.2217" upper="-0.0523" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_2_joint_1" type="revolute">
    <parent link="finger_2_link_0"/><child link="finger_2_link_1"/>
    <origin xyz="0.020 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0495" upper="1.2218" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_2_joint_2" type="revolute">
    <parent link="finger_2_link_1"/><child link="finger_2_link_2"/>
    <origin xyz="0.050 -0.028 0" rpy="0 0 -0.52"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5708" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_2_joint_3" type="revolute">
    <parent link="finger_2_link_2"/><child link="finger_2_link_3"/>
    <origin xyz="0.039 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.2217" upper="-0.0523" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_middle_joint_1" type="revolute">
    <parent link="finger_middle_link_0"/><child link="finger_middle_link_1"/>
    <origin xyz="0.020 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0495" upper="1.2218" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_middle_joint_2" type="revolute">
    <parent link="finger_middle_link_1"/><child link="finger_middle_link_2"/>
    <origin xyz="0.050 -0.028 0" rpy="0 0 -0.52"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5708" effort="100" velocity="100"/>
  </joint>
  <joint name="finger_middle_joint_3" type="revolute">
    <parent link="finger_middle_link_2"/><child link="finger_middle_link_3"/>
    <origin xyz="0.039 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.2217" upper="-0.0523" effort="100" velocity="100"/>
  </joint>
</robot>
