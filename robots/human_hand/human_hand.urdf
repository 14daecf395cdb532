<?xml version="1.0"?>
<!-- Human hand (right), the operator side of telegrasp: a data glove's joint angles -> fingertips.
     Kinematics after Cohen et al. (seed 000) eq. 3: per finger an abduction joint about the base z axis,
     a -pi/2 twist, then three flexion joints in one plane (DH: Rz(q1) Rx(-pi/2) Rz(q2) Tx(a2) Rz(q3) Tx(a3)
     Rz(q4) Tx(a4)); the fingertip is the end of the distal segment. Segment lengths: Buchholz, Armstrong
     and Goldstein (1992), "Anthropometric data for describing the kinematics of the human hand",
     Ergonomics 35(3):261-273, Table 1, as fractions of hand length, here at the nominal 0.19 m; telegrasp
     scales every length by hand_length / 0.19 (--hand-length). Palm frame "hand_palm": origin at the wrist
     crease centre, y distal (toward the middle fingertip), z palmar (out of the palm), x = y × z radial
     (toward the thumb). Flexion is positive toward the palm; finger abduction is positive radially.
     Joint limits are typical active ranges of motion. Collision: capsules per phalanx, a box palm. -->
<robot name="human_hand">
  <link name="hand_palm">
    <collision name="box"><origin xyz="0 0.0450 0" rpy="0 0 0"/><geometry><box size="0.085 0.0900 0.03"/></geometry></collision>
  </link>
  <link name="thumb_base"/>
  <link name="thumb_link1">
  </link>
  <link name="thumb_link2">
    <collision name="capsule"><origin xyz="0.02385 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0110" length="0.04769"/></geometry></collision>
  </link>
  <link name="thumb_link3">
    <collision name="capsule"><origin xyz="0.01862 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0110" length="0.03724"/></geometry></collision>
  </link>
  <link name="thumb_link4">
    <collision name="capsule"><origin xyz="0.01501 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0099" length="0.03002"/></geometry></collision>
  </link>
  <link name="index_base"/>
  <link name="index_link1">
  </link>
  <link name="index_link2">
    <collision name="capsule"><origin xyz="0.02518 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0090" length="0.05035"/></geometry></collision>
  </link>
  <link name="index_link3">
    <collision name="capsule"><origin xyz="0.01358 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0090" length="0.02717"/></geometry></collision>
  </link>
  <link name="index_link4">
    <collision name="capsule"><origin xyz="0.00922 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0081" length="0.01843"/></geometry></collision>
  </link>
  <link name="middle_base"/>
  <link name="middle_link1">
  </link>
  <link name="middle_link2">
    <collision name="capsule"><origin xyz="0.02632 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0090" length="0.05263"/></geometry></collision>
  </link>
  <link name="middle_link3">
    <collision name="capsule"><origin xyz="0.01615 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0090" length="0.03230"/></geometry></collision>
  </link>
  <link name="middle_link4">
    <collision name="capsule"><origin xyz="0.01026 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0081" length="0.02052"/></geometry></collision>
  </link>
  <link name="ring_base"/>
  <link name="ring_link1">
  </link>
  <link name="ring_link2">
    <collision name="capsule"><origin xyz="0.02461 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0085" length="0.04921"/></geometry></collision>
  </link>
  <link name="ring_link3">
    <collision name="capsule"><origin xyz="0.01568 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0085" length="0.03135"/></geometry></collision>
  </link>
  <link name="ring_link4">
    <collision name="capsule"><origin xyz="0.01017 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0077" length="0.02033"/></geometry></collision>
  </link>
  <link name="little_base"/>
  <link name="little_link1">
  </link>
  <link name="little_link2">
    <collision name="capsule"><origin xyz="0.01957 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0080" length="0.03914"/></geometry></collision>
  </link>
  <link name="little_link3">
    <collision name="capsule"><origin xyz="0.01112 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0080" length="0.02223"/></geometry></collision>
  </link>
  <link name="little_link4">
    <collision name="capsule"><origin xyz="0.00884 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.0072" length="0.01767"/></geometry></collision>
  </link>
  <joint name="thumb_base_fixed" type="fixed">
    <parent link="hand_palm"/><child link="thumb_base"/>
    <origin xyz="0.02000 0.03000 0.01000" rpy="2.094395102393 -0.000000000000 0.785398163397"/>
  </joint>
  <joint name="thumb_cmc_abduction" type="revolute">
    <parent link="thumb_base"/><child link="thumb_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1" effort="5" velocity="10"/>
  </joint>
  <joint name="thumb_cmc_flexion" type="revolute">
    <parent link="thumb_link1"/><child link="thumb_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.9" effort="5" velocity="10"/>
  </joint>
  <joint name="thumb_mcp" type="revolute">
    <parent link="thumb_link2"/><child link="thumb_link3"/>
    <origin xyz="0.04769 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="1" effort="5" velocity="10"/>
  </joint>
  <joint name="thumb_ip" type="revolute">
    <parent link="thumb_link3"/><child link="thumb_link4"/>
    <origin xyz="0.03724 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1.4" effort="5" velocity="10"/>
  </joint>
  <joint name="index_base_fixed" type="fixed">
    <parent link="hand_palm"/><child link="index_base"/>
    <origin xyz="0.02200 0.08436 0.00000" rpy="3.141592653590 0.000000000000 1.570796326795"/>
  </joint>
  <joint name="index_abduction" type="revolute">
    <parent link="index_base"/><child link="index_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="5" velocity="10"/>
  </joint>
  <joint name="index_mcp" type="revolute">
    <parent link="index_link1"/><child link="index_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="1.57" effort="5" velocity="10"/>
  </joint>
  <joint name="index_pip" type="revolute">
    <parent link="index_link2"/><child link="index_link3"/>
    <origin xyz="0.05035 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.75" effort="5" velocity="10"/>
  </joint>
  <joint name="index_dip" type="revolute">
    <parent link="index_link3"/><child link="index_link4"/>
    <origin xyz="0.02717 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.4" effort="5" velocity="10"/>
  </joint>
  <joint name="middle_base_fixed" type="fixed">
    <parent link="hand_palm"/><child link="middle_base"/>
    <origin xyz="0.00000 0.08417 0.00000" rpy="3.141592653590 0.000000000000 1.570796326795"/>
  </joint>
  <joint name="middle_abduction" type="revolute">
    <parent link="middle_base"/><child link="middle_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="5" velocity="10"/>
  </joint>
  <joint name="middle_mcp" type="revolute">
    <parent link="middle_link1"/><child link="middle_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="1.57" effort="5" velocity="10"/>
  </joint>
  <joint name="middle_pip" type="revolute">
    <parent link="middle_link2"/><child link="middle_link3"/>
    <origin xyz="0.05263 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.75" effort="5" velocity="10"/>
  </joint>
  <joint name="middle_dip" type="revolute">
    <parent link="middle_link3"/><child link="middle_link4"/>
    <origin xyz="0.03230 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.4" effort="5" velocity="10"/>
  </joint>
  <joint name="ring_base_fixed" type="fixed">
    <parent link="hand_palm"/><child link="ring_base"/>
    <origin xyz="-0.02000 0.07714 0.00000" rpy="3.141592653590 0.000000000000 1.570796326795"/>
  </joint>
  <joint name="ring_abduction" type="revolute">
    <parent link="ring_base"/><child link="ring_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="5" velocity="10"/>
  </joint>
  <joint name="ring_mcp" type="revolute">
    <parent link="ring_link1"/><child link="ring_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="1.57" effort="5" velocity="10"/>
  </joint>
  <joint name="ring_pip" type="revolute">
    <parent link="ring_link2"/><child link="ring_link3"/>
    <origin xyz="0.04921 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.75" effort="5" velocity="10"/>
  </joint>
  <joint name="ring_dip" type="revolute">
    <parent link="ring_link3"/><child link="ring_link4"/>
    <origin xyz="0.03135 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.4" effort="5" velocity="10"/>
  </joint>
  <joint name="little_base_fixed" type="fixed">
    <parent link="hand_palm"/><child link="little_base"/>
    <origin xyz="-0.03800 0.06935 0.00000" rpy="3.141592653590 0.000000000000 1.570796326795"/>
  </joint>
  <joint name="little_abduction" type="revolute">
    <parent link="little_base"/><child link="little_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.35" effort="5" velocity="10"/>
  </joint>
  <joint name="little_mcp" type="revolute">
    <parent link="little_link1"/><child link="little_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="1.57" effort="5" velocity="10"/>
  </joint>
  <joint name="little_pip" type="revolute">
    <parent link="little_link2"/><child link="little_link3"/>
    <origin xyz="0.03914 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.75" effort="5" velocity="10"/>
  </joint>
  <joint name="little_dip" type="revolute">
    <parent link="little_link3"/><child link="little_link4"/>
    <origin xyz="0.02223 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.4" effort="5" velocity="10"/>
  </joint>
</robot>
