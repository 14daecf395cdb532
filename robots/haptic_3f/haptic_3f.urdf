<?xml version="1.0"?>
<!-- Three-finger haptic master (the operator device of Suarez-Ruiz et al., seed 001), written for telegrasp.
     The device reports thumb, index and middle thimble positions; each finger is modelled as its thimble
     point moved by three prismatic joints along the base x, y, z axes from the centre of that finger's
     workspace, with the joint limits bounding the workspace box. Base frame "haptic_base": x to the
     operator's right, y away from the operator (distal), z up. Units: m. The real workspace is torus-like;
     the boxes are the part of it the mapping uses. Collision: a 9 mm sphere per thimble. -->
<robot name="haptic_3f">
  <link name="haptic_base"/>
  <link name="thumb_slide_x"/>
  <link name="thumb_slide_y"/>
  <link name="thumb_thimble">
    <collision name="sphere"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="index_slide_x"/>
  <link name="index_slide_y"/>
  <link name="index_thimble">
    <collision name="sphere"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="middle_slide_x"/>
  <link name="middle_slide_y"/>
  <link name="middle_thimble">
    <collision name="sphere"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <joint name="thumb_x" type="prismatic">
    <parent link="haptic_base"/><child link="thumb_slide_x"/>
    <origin xyz="0.0000 -0.0400 0.0000" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.0450" upper="0.0450" effort="3" velocity="2"/>
  </joint>
  <joint name="thumb_y" type="prismatic">
    <parent link="thumb_slide_x"/><child link="thumb_slide_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.0400" upper="0.0400" effort="3" velocity="2"/>
  </joint>
  <joint name="thumb_z" type="prismatic">
    <parent link="thumb_slide_y"/><child link="thumb_thimble"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0400" upper="0.0400" effort="3" velocity="2"/>
  </joint>
  <joint name="index_x" type="prismatic">
    <parent link="haptic_base"/><child link="index_slide_x"/>
    <origin xyz="-0.0250 0.0500 0.0000" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.0450" upper="0.0450" effort="3" velocity="2"/>
  </joint>
  <joint name="index_y" type="prismatic">
    <parent link="index_slide_x"/><child link="index_slide_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.0450" upper="0.0450" effort="3" velocity="2"/>
  </joint>
  <joint name="index_z" type="prismatic">
    <parent link="index_slide_y"/><child link="index_thimble"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0400" upper="0.0400" effort="3" velocity="2"/>
  </joint>
  <joint name="middle_x" type="prismatic">
    <parent link="haptic_base"/><child link="middle_slide_x"/>
    <origin xyz="0.0250 0.0500 0.0000" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.0450" upper="0.0450" effort="3" velocity="2"/>
  </joint>
  <joint name="middle_y" type="prismatic">
    <parent link="middle_slide_x"/><child link="middle_slide_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.0450" upper="0.0450" effort="3" velocity="2"/>
  </joint>
  <joint name="middle_z" type="prismatic">
    <parent link="middle_slide_y"/><child link="middle_thimble"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0400" upper="0.0400" effort="3" velocity="2"/>
  </joint>
</robot>
