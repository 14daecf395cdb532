<?xml version="1.0"?>
<!-- Schunk SVH 5-finger hand (right), written for telegrasp.
     Joint names, origins, axes and limits follow the SCHUNK SVH description (schunk_svh_description,
     ros2 branch), with the right_hand_ prefix; j5 is fixed as there. The coupled joints (j3, j4, j12-j17,
     index_spread, ring_spread) are driven through actuation.yaml, not <mimic> tags.
     Collision geometry: capsules (cylinder in <collision name="capsule...">, see robots/README.md) and
     boxes fitted to cover the upstream meshes. Base frame: right_hand_base_link. Units: m, rad. -->
<robot name="schunk_svh">
  <link name="right_hand_base_link">
    <inertial><mass value="0.57743"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_e1">
  </link>
  <link name="right_hand_e2">
    <inertial><mass value="0.46184"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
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
    <inertial><mass value="0.0739"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_virtual_a">
  </link>
  <link name="right_hand_a">
    <inertial><mass value="0.41222"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_b">
    <inertial><mass value="0.08224"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_c">
    <inertial><mass value="0.06198"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_virtual_l">
    <inertial><mass value="0.02383"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_l">
    <inertial><mass value="0.13003"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_p">
    <inertial><mass value="0.03264"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_t">
    <inertial><mass value="0.0324"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_virtual_k">
    <inertial><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_k">
    <inertial><mass value="0.13474"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_o">
    <inertial><mass value="0.0422"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_s">
    <inertial><mass value="0.03239"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_virtual_j">
    <inertial><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_j">
    <inertial><mass value="0.1377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_n">
    <inertial><mass value="0.04207"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_r">
    <inertial><mass value="0.03229"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_virtual_i">
    <inertial><mass value="0.02377"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_i">
    <inertial><mass value="0.12544"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_m">
    <inertial><mass value="0.02488"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="right_hand_q">
    <inertial><mass value="0.03234"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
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
