<?xml version="1.0"?>
<!-- Schunk SVH 5-finger hand (right), written for telegrasp.
     Joint names, origins, axes and limits follow the SCHUNK SVH description (schunk_svh_description,
     ros2 branch), with the right_hand_ prefix; j5 is fixed as there. The coupled joints (j3, j4, j12-j17,
     index_spread, ring_spread) are driven through actuation.yaml, not <mimic> tags.
     Collision geometry: capsules (cylinder in <collision name="capsule...">, see robots/README.md) and
     boxes fitted to cover the upstream meshes. Base frame: right_hand_base_link. Units: m, rad. -->
<robot name="schunk_svh">
  <link name="right_hand_base_link">
    <inertial><origin xyz="0.00000 0.00000 0.02280"/><mass value="0.57743"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="-0.00000 -0.00000 0.02280" rpy="0.00000 -0.00000 0.68740"/>
      <geometry><box size="0.09000 0.09000 0.04600"/></geometry>
    </collision>
  </link>
  <link name="right_hand_e1">
    <collision name="box">
      <origin xyz="-0.00910 0.00460 0.09810" rpy="0.01360 -0.05250 -0.02100"/>
      <geometry><box size="0.05300 0.04120 0.04920"/></geometry>
    </collision>
    <collision name="box1">
      <origin xyz="-0.00540 0.01310 0.03630" rpy="0.01270 -0.05580 -0.09020"/>
      <geometry><box size="0.05450 0.05820 0.07630"/></geometry>
    </collision>
    <collision name="box2">
      <origin xyz="0.02750 0.01200 0.01360" rpy="-0.00560 -0.05530 -0.09020"/>
      <geometry><box size="0.00970 0.03400 0.02760"/></geometry>
    </collision>
  </link>
  <link name="right_hand_e2">
    <inertial><origin xyz="0.01242 -0.00106 0.02571"/><mass value="0.46184"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.01110 -0.01570 0.03220" rpy="0.03190 0.12260 -0.00780"/>
      <geometry><box size="0.04580 0.01070 0.08790"/></geometry>
    </collision>
    <collision name="box1">
      <origin xyz="0.01310 0.00640 0.02240" rpy="0.00010 0.00260 0.00080"/>
      <geometry><box size="0.03650 0.03550 0.06520"/></geometry>
    </collision>
  </link>
  <link name="right_hand_e3">
  </link>
  <link name="right_hand_e">
  </link>
  <link name="right_hand_e4">
  </link>
  <link name="right_hand_e5">
  </link>
  <link name="right_hand_d">
  </link>
  <link name="right_hand_h">
  </link>
  <link name="right_hand_d2">
  </link>
  <link name="right_hand_z">
    <inertial><origin xyz="0.00000 0.00090 0.04210"/><mass value="0.0739"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.00000 0.00090 0.04210" rpy="0.09660 -0.00000 0.00000"/>
      <geometry><box size="0.03080 0.02350 0.03610"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_a">
  </link>
  <link name="right_hand_a">
    <inertial><origin xyz="0.02340 0.00075 0.00000"/><mass value="0.41222"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.02340 0.00075 0.00000" rpy="0.00000 1.57080 -0.03177"/>
      <geometry><cylinder radius="0.01700" length="0.04722"/></geometry>
    </collision>
  </link>
  <link name="right_hand_b">
    <inertial><origin xyz="0.01150 0.00000 0.00000"/><mass value="0.08224"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01150 0.00000 -0.00000" rpy="0.00000 1.57080 0.00000"/>
      <geometry><cylinder radius="0.01610" length="0.02300"/></geometry>
    </collision>
  </link>
  <link name="right_hand_c">
    <inertial><origin xyz="0.00965 0.00065 0.00000"/><mass value="0.06198"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.00965 0.00065 0.00000" rpy="0.00000 1.57080 -3.12173"/>
      <geometry><cylinder radius="0.01100" length="0.01510"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_l">
    <inertial><origin xyz="-0.00055 0.00000 0.00060"/><mass value="0.02383"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="-0.00055 0.00000 0.00060" rpy="0.00000 2.92504 3.14159"/>
      <geometry><cylinder radius="0.01270" length="0.00512"/></geometry>
    </collision>
  </link>
  <link name="right_hand_l">
    <inertial><origin xyz="0.02395 0.00080 0.00000"/><mass value="0.13003"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.02395 0.00080 0.00000" rpy="0.00000 1.57080 0.00000"/>
      <geometry><cylinder radius="0.01070" length="0.04690"/></geometry>
    </collision>
  </link>
  <link name="right_hand_p">
    <inertial><origin xyz="0.01185 0.00005 0.00000"/><mass value="0.03264"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01185 0.00005 0.00000" rpy="0.00000 1.57080 -3.13737"/>
      <geometry><cylinder radius="0.01130" length="0.02370"/></geometry>
    </collision>
  </link>
  <link name="right_hand_t">
    <inertial><origin xyz="0.00750 0.00010 0.00000"/><mass value="0.0324"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.00750 0.00010 0.00000" rpy="0.00000 1.57080 3.14159"/>
      <geometry><cylinder radius="0.00880" length="0.01280"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_k">
    <inertial><origin xyz="-0.00055 0.00000 0.00060"/><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="-0.00055 -0.00000 0.00060" rpy="0.00000 0.21655 0.00000"/>
      <geometry><cylinder radius="0.01270" length="0.00512"/></geometry>
    </collision>
  </link>
  <link name="right_hand_k">
    <inertial><origin xyz="0.02505 0.00090 0.00000"/><mass value="0.13474"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.02505 0.00090 -0.00000" rpy="0.00000 1.57080 -3.13351"/>
      <geometry><cylinder radius="0.01060" length="0.04950"/></geometry>
    </collision>
  </link>
  <link name="right_hand_o">
    <inertial><origin xyz="0.01485 0.00005 0.00000"/><mass value="0.0422"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01485 0.00005 0.00000" rpy="0.00000 1.57080 0.00337"/>
      <geometry><cylinder radius="0.01130" length="0.02970"/></geometry>
    </collision>
  </link>
  <link name="right_hand_s">
    <inertial><origin xyz="0.00750 0.00005 0.00000"/><mass value="0.03239"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.00750 0.00005 0.00000" rpy="0.00000 1.57080 -3.13378"/>
      <geometry><cylinder radius="0.00890" length="0.01280"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_j">
    <inertial><origin xyz="-0.00055 0.00000 -0.00055"/><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="-0.00055 0.00000 -0.00055" rpy="0.00000 0.22083 3.14159"/>
      <geometry><cylinder radius="0.01270" length="0.00502"/></geometry>
    </collision>
  </link>
  <link name="right_hand_j">
    <inertial><origin xyz="0.02395 0.00005 0.00000"/><mass value="0.1377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.02395 0.00005 0.00000" rpy="0.00000 1.57080 -0.04624"/>
      <geometry><cylinder radius="0.01080" length="0.04975"/></geometry>
    </collision>
  </link>
  <link name="right_hand_n">
    <inertial><origin xyz="0.01485 0.00005 0.00000"/><mass value="0.04207"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.01485 0.00005 0.00000" rpy="0.00000 1.57080 0.00337"/>
      <geometry><cylinder radius="0.01130" length="0.02970"/></geometry>
    </collision>
  </link>
  <link name="right_hand_r">
    <inertial><origin xyz="0.00750 0.00010 0.00000"/><mass value="0.03229"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.00750 0.00010 0.00000" rpy="0.00000 1.57080 0.00000"/>
      <geometry><cylinder radius="0.00880" length="0.01280"/></geometry>
    </collision>
  </link>
  <link name="right_hand_virtual_i">
    <inertial><origin xyz="-0.00060 0.00000 -0.00050"/><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="-0.00060 0.00000 -0.00050" rpy="0.00000 0.23554 3.14159"/>
      <geometry><cylinder radius="0.01270" length="0.00514"/></geometry>
    </collision>
  </link>
  <link name="right_hand_i">
    <inertial><origin xyz="0.02135 0.00075 0.00000"/><mass value="0.12544"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.02135 0.00075 0.00000" rpy="0.00000 1.57080 3.11185"/>
      <geometry><cylinder radius="0.01080" length="0.04372"/></geometry>
    </collision>
  </link>
  <link name="right_hand_m">
    <inertial><origin xyz="0.01080 -0.00100 0.00000"/><mass value="0.02488"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="box">
      <origin xyz="0.01080 -0.00100 -0.00000" rpy="0.00000 0.00000 0.00190"/>
      <geometry><box size="0.03400 0.01450 0.02040"/></geometry>
    </collision>
  </link>
  <link name="right_hand_q">
    <inertial><origin xyz="0.00750 0.00010 0.00000"/><mass value="0.03234"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision name="capsule">
      <origin xyz="0.00750 0.00010 0.00000" rpy="0.00000 1.57080 3.14159"/>
      <geometry><cylinder radius="0.00880" length="0.01280"/></geometry>
    </collision>
  </link>
  <joint name="right_hand_f4" type="fixed">
    <parent link="right_hand_base_link"/><child link="right_hand_e1"/>
    <origin xyz="0 -0.01313 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f1" type="fixed">
    <parent link="right_hand_e1"/><child link="right_hand_d"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f2" type="fixed">
    <parent link="right_hand_d"/><child link="right_hand_h"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f3" type="fixed">
    <parent link="right_hand_h"/><child link="right_hand_d2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_j5" type="fixed">
    <parent link="right_hand_e1"/><child link="right_hand_e2"/>
    <origin xyz="0.0184 0.006 0.0375" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f5" type="fixed">
    <parent link="right_hand_e2"/><child link="right_hand_e3"/>
    <origin xyz="0 -0.006 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f6" type="fixed">
    <parent link="right_hand_e3"/><child link="right_hand_e"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f7" type="fixed">
    <parent link="right_hand_e"/><child link="right_hand_e4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_f8" type="fixed">
    <parent link="right_hand_e"/><child link="right_hand_e5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_Thumb_Opposition" type="revolute">
    <parent link="right_hand_e1"/><child link="right_hand_z"/>
    <origin xyz="-0.0169 0.02626 0" rpy="0 0.2618 1.571"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.9879" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Thumb_Helper" type="fixed">
    <parent link="right_hand_z"/><child link="right_hand_virtual_a"/>
    <origin xyz="0 0 0.04596" rpy="0 -1.5707 3.1416"/>
  </joint>
  <joint name="right_hand_Thumb_Flexion" type="revolute">
    <parent link="right_hand_virtual_a"/><child link="right_hand_a"/>
    <origin xyz="0 0 0" rpy="0 0 -0.9704"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.9704" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j3" type="revolute">
    <parent link="right_hand_a"/><child link="right_hand_b"/>
    <origin xyz="0.0485 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.98506" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j4" type="revolute">
    <parent link="right_hand_b"/><child link="right_hand_c"/>
    <origin xyz="0.030 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.406" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_index_spread" type="revolute">
    <parent link="right_hand_d2"/><child link="right_hand_virtual_l"/>
    <origin xyz="-0.025 0 0.110" rpy="0 -1.5707 1.5707"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.28833" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Index_Finger_Proximal" type="revolute">
    <parent link="right_hand_virtual_l"/><child link="right_hand_l"/>
    <origin xyz="0 0 0" rpy="-1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.79849" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Index_Finger_Distal" type="revolute">
    <parent link="right_hand_l"/><child link="right_hand_p"/>
    <origin xyz="0.04804 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j14" type="revolute">
    <parent link="right_hand_p"/><child link="right_hand_t"/>
    <origin xyz="0.026 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.394" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_middle_spread_dummy" type="fixed">
    <parent link="right_hand_d"/><child link="right_hand_virtual_k"/>
    <origin xyz="0 0 0.110" rpy="0 -1.5707 1.5707"/>
  </joint>
  <joint name="right_hand_Middle_Finger_Proximal" type="revolute">
    <parent link="right_hand_virtual_k"/><child link="right_hand_k"/>
    <origin xyz="0 0 0" rpy="-1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.79849" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Middle_Finger_Distal" type="revolute">
    <parent link="right_hand_k"/><child link="right_hand_o"/>
    <origin xyz="0.05004 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j15" type="revolute">
    <parent link="right_hand_o"/><child link="right_hand_s"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_ring_spread" type="revolute">
    <parent link="right_hand_e5"/><child link="right_hand_virtual_j"/>
    <origin xyz="0.003855 0 0.0655" rpy="-1.5707 -1.5707 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.28833" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Ring_Finger" type="revolute">
    <parent link="right_hand_virtual_j"/><child link="right_hand_j"/>
    <origin xyz="0 0 0" rpy="1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.98175" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j12" type="revolute">
    <parent link="right_hand_j"/><child link="right_hand_n"/>
    <origin xyz="0.05004 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j16" type="revolute">
    <parent link="right_hand_n"/><child link="right_hand_r"/>
    <origin xyz="0.032 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.395" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Finger_Spread" type="revolute">
    <parent link="right_hand_e4"/><child link="right_hand_virtual_i"/>
    <origin xyz="0.025355 0 0.056" rpy="-1.5707 -1.5707 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5829" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_Pinky" type="revolute">
    <parent link="right_hand_virtual_i"/><child link="right_hand_i"/>
    <origin xyz="0 0 0" rpy="1.5707 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.98175" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j13" type="revolute">
    <parent link="right_hand_i"/><child link="right_hand_m"/>
    <origin xyz="0.04454 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.334" effort="1000" velocity="1"/>
  </joint>
  <joint name="right_hand_j17" type="revolute">
    <parent link="right_hand_m"/><child link="right_hand_q"/>
    <origin xyz="0.022 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.3971" effort="1000" velocity="1"/>
  </joint>
</robot>
