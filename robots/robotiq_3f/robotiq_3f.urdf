<?xml version="1.0"?>
<!-- Robotiq 3-Finger Adaptive Gripper, written for telegrasp.
     Link and joint names, origins, axes and limits follow the ROS-Industrial articulated description
     (robotiq_3f_gripper_visualization, kinetic-devel) so that ROS data lines up.
     Physical finger A = finger_middle (the "thumb", fixed to the palm), B = finger_2, C = finger_1.
     Collision geometry: oriented boxes fitted around the upstream collision meshes (each link's mesh cut
     into up to four slabs along its longest axis, one box per slab, inflated 0.2 mm) by
     tests/tools/fit_collision_boxes; coverage is tested in tests/model/collision_geometry_test.cpp and the
     false-alarm rate against the meshes in tests/collision/conservative_test.cpp.
     Base frame: palm. Units: m, rad. -->
<robot name="robotiq_3f">
  <link name="palm">
    <inertial><origin xyz="-0.00378 -0.00159 0.00000"/><mass value="1.3"/><inertia ixx="0.006012" ixy="0.000079" ixz="-0.00024" iyy="0.012892" iyz="0" izz="0.002435"/></inertial>
    <!-- palm: 1 box(es), volume 0.00182 m^3 = 1.00 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00378 -0.00159 0.00000" rpy="0.00000 -0.00000 0.00000"/>
      <geometry><box size="0.13364 0.10518 0.13057"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <link name="finger_1_link_0">
    <inertial><origin xyz="0.00471 0.00794 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_1_link_0: 1 box(es), volume 5.89e-05 m^3 = 1.00 x its vertex AABB -->
    <collision name="box">
      <origin xyz="0.00471 0.00794 0.00000" rpy="0.00000 -0.00000 0.00000"/>
      <geometry><box size="0.04351 0.04485 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_1">
    <inertial><origin xyz="0.01878 -0.02434 0.00000"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_1_link_1: 2 box(es), volume 0.000136 m^3 = 0.68 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00207 -0.01145 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04558 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.04231 -0.03889 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04038 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_2">
    <inertial><origin xyz="0.01262 -0.00905 -0.00055"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_1_link_2: 4 box(es), volume 6.47e-05 m^3 = 0.83 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.01394 -0.01623 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02907 0.02541"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00281 -0.01065 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03471 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01998 -0.00662 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03349 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.03755 -0.00406 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02905 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_3">
    <inertial><origin xyz="0.00895 0.00295 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_1_link_3: 4 box(es), volume 3.04e-05 m^3 = 0.49 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00222 -0.01161 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02305 0.01429 0.02602"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00566 -0.00018 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02279 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01453 0.01058 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01899 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.02458 0.02051 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01230 0.01429 0.02983"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_0">
    <inertial><origin xyz="0.00471 0.00794 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_2_link_0: 1 box(es), volume 5.89e-05 m^3 = 1.00 x its vertex AABB -->
    <collision name="box">
      <origin xyz="0.00471 0.00794 0.00000" rpy="0.00000 -0.00000 0.00000"/>
      <geometry><box size="0.04351 0.04485 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_1">
    <inertial><origin xyz="0.01878 -0.02434 0.00000"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_2_link_1: 2 box(es), volume 0.000136 m^3 = 0.68 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00207 -0.01145 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04558 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.04231 -0.03889 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04038 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_2">
    <inertial><origin xyz="0.01262 -0.00905 -0.00055"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_2_link_2: 4 box(es), volume 6.47e-05 m^3 = 0.83 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.01394 -0.01623 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02907 0.02541"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00281 -0.01065 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03471 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01998 -0.00662 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03349 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.03755 -0.00406 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02905 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_3">
    <inertial><origin xyz="0.00895 0.00295 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_2_link_3: 4 box(es), volume 3.04e-05 m^3 = 0.49 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00222 -0.01161 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02305 0.01429 0.02602"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00566 -0.00018 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02279 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01453 0.01058 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01899 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.02458 0.02051 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01230 0.01429 0.02983"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_0">
    <inertial><origin xyz="0.00471 0.00794 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_middle_link_0: 1 box(es), volume 5.89e-05 m^3 = 1.00 x its vertex AABB -->
    <collision name="box">
      <origin xyz="0.00471 0.00794 0.00000" rpy="0.00000 -0.00000 0.00000"/>
      <geometry><box size="0.04351 0.04485 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_1">
    <inertial><origin xyz="0.01878 -0.02434 0.00000"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_middle_link_1: 2 box(es), volume 0.000136 m^3 = 0.68 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00207 -0.01145 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04558 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.04231 -0.03889 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.05251 0.04038 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_2">
    <inertial><origin xyz="0.01262 -0.00905 -0.00055"/><mass value="0.15"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_middle_link_2: 4 box(es), volume 6.47e-05 m^3 = 0.83 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.01394 -0.01623 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02907 0.02541"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00281 -0.01065 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03471 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01998 -0.00662 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.03349 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.03755 -0.00406 -0.00055" rpy="0.00000 -0.00000 0.26180"/>
      <geometry><box size="0.01803 0.02905 0.03113"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_3">
    <inertial><origin xyz="0.00895 0.00295 0.00000"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <!-- finger_middle_link_3: 4 box(es), volume 3.04e-05 m^3 = 0.49 x its vertex AABB -->
    <collision name="box">
      <origin xyz="-0.00222 -0.01161 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02305 0.01429 0.02602"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.00566 -0.00018 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.02279 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.01453 0.01058 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01899 0.01429 0.03113"/></geometry>
    </collision>
    <collision name="box">
      <origin xyz="0.02458 0.02051 0.00000" rpy="3.14159 -3.14159 2.53945"/>
      <geometry><box size="0.01230 0.01429 0.02983"/></geometry>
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
