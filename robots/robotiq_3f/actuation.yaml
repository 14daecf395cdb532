# Robotiq 3-Finger Adaptive Gripper — actuation, fingertips and modes for telegrasp.
# Schema: robots/README.md. Units: actuator values in the manual's position counts (0 = open,
# 255 = closed; real-valued so planners may interpolate, the driver rounds to the register byte).
format: telegrasp-actuation/1
name: robotiq_3f
description: Robotiq 3-Finger Adaptive Gripper (4 motors, 11 joints, under-actuated fingers)
urdf: robotiq_3f.urdf

# Register order rPRA, rPRB, rPRC, rPRS. A = finger_middle, B = finger_2, C = finger_1.
actuators:
  - {name: finger_a, unit: counts, min: 0, max: 255, max_speed: 255, home: 0, underactuated: true}
  - {name: finger_b, unit: counts, min: 0, max: 255, max_speed: 255, home: 0, underactuated: true}
  - {name: finger_c, unit: counts, min: 0, max: 255, max_speed: 255, home: 0, underactuated: true}
  - {name: scissor,  unit: counts, min: 0, max: 255, max_speed: 255, home: 132.3}

# Free-motion (no contact) under-actuation model (Indiana Univ. TR711 §4.1, as used by the ROS drivers),
# with m1 = 1.2218/140 rad/count and m2 = 1.5708/100 rad/count:
#   joint_1 = m1·g up to g = 140, then its limit 1.2218;
#   joint_2 = 0 up to g = 140, then m2·(g − 140) up to its limit 1.5708 at g = 240;
#   joint_3 = −m1·g until it reaches its limit −1.2217 (at g ≈ 140), so the distal phalanx keeps its
#             orientation while the proximal one closes.
# The ROS publishers jump joint_3 to its limit at g = 110 (a discontinuity); this model stays continuous
# (planners interpolate in actuator space). Every joint is also clamped to its URDF limits, so below
# g ≈ 6 the finger rests at joint_1 = 0.0495, joint_3 = −0.0523 and does not move.
# Scissor: palm_finger_2 (B) = −0.192 + g·0.3704/255 and palm_finger_1 (C) = −(that).
couplings:
  - {joint: finger_middle_joint_1, actuator: finger_a, knots: [[0, 0.0], [140, 1.2218]]}
  - {joint: finger_middle_joint_2, actuator: finger_a, knots: [[140, 0.0], [240, 1.5708]]}
  - {joint: finger_middle_joint_3, actuator: finger_a, knots: [[0, 0.0], [140, -1.2218]]}
  - {joint: finger_2_joint_1, actuator: finger_b, knots: [[0, 0.0], [140, 1.2218]]}
  - {joint: finger_2_joint_2, actuator: finger_b, knots: [[140, 0.0], [240, 1.5708]]}
  - {joint: finger_2_joint_3, actuator: finger_b, knots: [[0, 0.0], [140, -1.2218]]}
  - {joint: finger_1_joint_1, actuator: finger_c, knots: [[0, 0.0], [140, 1.2218]]}
  - {joint: finger_1_joint_2, actuator: finger_c, knots: [[140, 0.0], [240, 1.5708]]}
  - {joint: finger_1_joint_3, actuator: finger_c, knots: [[0, 0.0], [140, -1.2218]]}
  - {joint: palm_finger_2_joint, actuator: scissor, knots: [[0, -0.192], [255, 0.1784]]}
  - {joint: palm_finger_1_joint, actuator: scissor, knots: [[0, 0.192], [255, -0.1784]]}

# Palm (base frame, m): a point on its centre line between the fingers and its outward normal; hold
# validation and grasp planning place objects along it.
palm: {point: [0.0, 0.0, 0.0], normal: [0, 1, 0]}

# Fingertip frames (not in the upstream description): the centroid of the flat palmar face of link_3's
# collision mesh (its largest face, 715 mm²); the normal is that face's outward normal, the mesh's +y
# turned by the 0.52 rad mesh yaw, the way joints 1-3 curl the finger.
fingertips:
  - {name: finger_a, link: finger_middle_link_3, position: [0.0175, 0.0192, 0.0], normal: [-0.4969, 0.8678, 0.0], max_force_n: 60}
  - {name: finger_b, link: finger_2_link_3, position: [0.0175, 0.0192, 0.0], normal: [-0.4969, 0.8678, 0.0], max_force_n: 60}
  - {name: finger_c, link: finger_1_link_3, position: [0.0175, 0.0192, 0.0], normal: [-0.4969, 0.8678, 0.0], max_force_n: 60}

# Modes. Scissor counts: 0 = B and C spread to their limits (wide), 132.3 = parallel (0 rad),
# 255 = B and C turned together (pinch). Operator fingers: index ↔ B (finger_2), middle ↔ C (finger_1).
modes:
  - name: basic
    description: fingers B and C parallel, opposing A (power and precision wraps)
    ready: {finger_a: 0, finger_b: 0, finger_c: 0, scissor: 132.3}
    closing: {finger_a: 1, finger_b: 1, finger_c: 1}
  # Pinch's ready scissor is 215, not the firmware's ~230: at 230 with the fingers open the distal links
  # of B and C come within 0.9 mm (collision boxes), inside the 1 mm planning margin.
  - name: pinch
    description: B and C turned together to act as one finger against A (palmar pinch, precision sphere)
    ready: {finger_a: 0, finger_b: 0, finger_c: 0, scissor: 215}
    closing: {finger_a: 1, finger_b: 1, finger_c: 1}
  - name: wide
    description: B and C spread to their limits (power sphere, large disks)
    ready: {finger_a: 0, finger_b: 0, finger_c: 0, scissor: 0}
    closing: {finger_a: 1, finger_b: 1, finger_c: 1}
  - name: scissor
    description: B and C close laterally on each other, A stays open (adduction grip)
    ready: {finger_a: 0, finger_b: 0, finger_c: 0, scissor: 0}
    closing: {scissor: 1}
  - name: ring
    description: individual finger control - A and C (the operator's thumb and middle) close, B stays out
    ready: {finger_a: 0, finger_b: 0, finger_c: 0, scissor: 132.3}
    closing: {finger_a: 1, finger_c: 1}

# Teleoperation: which operator finger drives which fingertip (seed 001: the thumb drives A, which
# opposes B and C; Ring mode closes the thumb and middle, i.e. A and C).
operator_fingers: {thumb: finger_a, index: finger_b, middle: finger_c}

# Joint-to-joint mapper (seed 000 §II): actuator = offset + sum(gain * glove joint), counts per rad.
# A finger's flexion (MCP + PIP + DIP, thumb CMC + MCP + IP) from open (~0.45 rad) to a fist (~2.3 rad)
# spans the finger's first two phases; the scissor follows the index-middle spread (spread -> wide,
# together -> pinch).
joint_mapping:
  - {actuator: finger_a, from: {thumb_cmc_flexion: 150, thumb_mcp: 150, thumb_ip: 150}, offset: -67}
  - {actuator: finger_b, from: {index_mcp: 110, index_pip: 110, index_dip: 110}, offset: -50}
  - {actuator: finger_c, from: {middle_mcp: 110, middle_pip: 110, middle_dip: 110}, offset: -50}
  - {actuator: scissor, from: {index_abduction: -400, middle_abduction: 400}, offset: 152.3}

# Pose mapper: one predefined pose per taxonomy grasp (seed 001 Table 1). Power grasps close through
# the second phase (wrap); precision grasps stop in the first (fingertip contact).
grasp_poses:
  - {grasp: large_diameter,     mode: basic,   open: {}, closed: {finger_a: 170, finger_b: 170, finger_c: 170}}
  - {grasp: small_diameter,     mode: basic,   open: {}, closed: {finger_a: 245, finger_b: 245, finger_c: 245}}
  - {grasp: medium_wrap,        mode: basic,   open: {}, closed: {finger_a: 215, finger_b: 215, finger_c: 215}}
  - {grasp: prismatic_2_finger, mode: basic,   open: {}, closed: {finger_a: 125, finger_b: 125, finger_c: 125}}
  - {grasp: power_disk,         mode: basic,   open: {scissor: 60}, closed: {finger_a: 190, finger_b: 190, finger_c: 190, scissor: 60}}
  - {grasp: power_sphere,       mode: basic,   open: {scissor: 20}, closed: {finger_a: 200, finger_b: 200, finger_c: 200, scissor: 20}}
  - {grasp: precision_disk,     mode: basic,   open: {scissor: 60}, closed: {finger_a: 120, finger_b: 120, finger_c: 120, scissor: 60}}
  - {grasp: palmar_pinch,       mode: pinch,   open: {}, closed: {finger_a: 135, finger_b: 135, finger_c: 135}}
  - {grasp: precision_sphere,   mode: pinch,   open: {}, closed: {finger_a: 115, finger_b: 115, finger_c: 115}}
  - {grasp: parallel_extension, mode: pinch,   open: {}, closed: {finger_a: 100, finger_b: 100, finger_c: 100}}
  - {grasp: adduction_grip,     mode: scissor, open: {}, closed: {scissor: 200}}
  - {grasp: tip_pinch,          mode: ring,    open: {}, closed: {finger_a: 135, finger_c: 135}}
