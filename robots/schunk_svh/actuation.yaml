# Schunk SVH 5-finger hand (right) — actuation, fingertips and modes for telegrasp.
# Schema: robots/README.md. Actuators are the 9 hardware channels in channel order, in rad.
# max_speed: the library's position-controller speed limit dwmx [ticks/s] times the channel's rad/tick
# from its default home settings (e.g. thumb flexion 65e3 × 5.706e-6 = 0.371 rad/s).
format: telegrasp-actuation/1
name: schunk_svh
description: Schunk SVH 5-finger hand, right (9 channels, 20 joints)
urdf: schunk_svh.urdf

actuators:
  - {name: Thumb_Flexion,          unit: rad, min: 0, max: 0.9704,  max_speed: 0.371, home: 0}   # ch 0
  - {name: Thumb_Opposition,       unit: rad, min: 0, max: 0.9879,  max_speed: 0.341, home: 0}   # ch 1
  - {name: Index_Finger_Distal,    unit: rad, min: 0, max: 1.334,   max_speed: 1.330, home: 0}   # ch 2
  - {name: Index_Finger_Proximal,  unit: rad, min: 0, max: 0.79849, max_speed: 0.800, home: 0}   # ch 3
  - {name: Middle_Finger_Distal,   unit: rad, min: 0, max: 1.334,   max_speed: 1.330, home: 0}   # ch 4
  - {name: Middle_Finger_Proximal, unit: rad, min: 0, max: 0.79849, max_speed: 0.800, home: 0}   # ch 5
  - {name: Ring_Finger,            unit: rad, min: 0, max: 0.98175, max_speed: 0.980, home: 0}   # ch 6
  - {name: Pinky,                  unit: rad, min: 0, max: 0.98175, max_speed: 0.980, home: 0}   # ch 7
  - {name: Finger_Spread,          unit: rad, min: 0, max: 0.5829,  max_speed: 0.322, home: 0}   # ch 8

# Channel → joint, q = multiplier · channel, each joint clamped at its own URDF limit
# (multipliers of the SVH description's <mimic> tags; e.g. j15 clamps at 1.334 < 1.0454 · 1.334).
couplings:
  - {joint: right_hand_Thumb_Flexion,          actuator: Thumb_Flexion, multiplier: 1.0}
  - {joint: right_hand_j3,                     actuator: Thumb_Flexion, multiplier: 1.01511}
  - {joint: right_hand_j4,                     actuator: Thumb_Flexion, multiplier: 1.44889}
  - {joint: right_hand_Thumb_Opposition,       actuator: Thumb_Opposition, multiplier: 1.0}
  - {joint: right_hand_Index_Finger_Distal,    actuator: Index_Finger_Distal, multiplier: 1.0}
  - {joint: right_hand_j14,                    actuator: Index_Finger_Distal, multiplier: 1.0450}
  - {joint: right_hand_Index_Finger_Proximal,  actuator: Index_Finger_Proximal, multiplier: 1.0}
  - {joint: right_hand_Middle_Finger_Distal,   actuator: Middle_Finger_Distal, multiplier: 1.0}
  - {joint: right_hand_j15,                    actuator: Middle_Finger_Distal, multiplier: 1.0454}
  - {joint: right_hand_Middle_Finger_Proximal, actuator: Middle_Finger_Proximal, multiplier: 1.0}
  - {joint: right_hand_Ring_Finger,            actuator: Ring_Finger, multiplier: 1.0}
  - {joint: right_hand_j12,                    actuator: Ring_Finger, multiplier: 1.3588}
  - {joint: right_hand_j16,                    actuator: Ring_Finger, multiplier: 1.42093}
  - {joint: right_hand_Pinky,                  actuator: Pinky, multiplier: 1.0}
  - {joint: right_hand_j13,                    actuator: Pinky, multiplier: 1.35880}
  - {joint: right_hand_j17,                    actuator: Pinky, multiplier: 1.42307}
  - {joint: right_hand_Finger_Spread,          actuator: Finger_Spread, multiplier: 1.0}
  - {joint: right_hand_index_spread,           actuator: Finger_Spread, multiplier: 0.5}
  - {joint: right_hand_ring_spread,            actuator: Finger_Spread, multiplier: 0.5}

# Palm (base frame, m): a point on its centre line just above the index/middle knuckles (z 0.11: power
# grasps then sit under the proximal phalanges, clear of the opposed thumb) and its
# outward (palmar) normal; hold validation and grasp planning place objects along it.
palm: {point: [0.005, 0.0, 0.12], normal: [0, 1, 0]}

# Fingertip frames (not upstream): where a +y ray from the middle of the palm-facing rubber pad of the
# distal mesh meets its surface; +y is palmar (flexion about +z moves the chain along link +x toward +y).
fingertips:
  - {name: thumb,  link: right_hand_c, position: [0.0115, 0.0106, 0.0], normal: [0, 1, 0], max_force_n: 10}
  - {name: index,  link: right_hand_t, position: [0.0125, 0.0082, 0.0], normal: [0, 1, 0], max_force_n: 10}
  - {name: middle, link: right_hand_s, position: [0.0125, 0.0081, 0.0], normal: [0, 1, 0], max_force_n: 10}
  - {name: ring,   link: right_hand_r, position: [0.0125, 0.0081, 0.0], normal: [0, 1, 0], max_force_n: 10}
  - {name: pinky,  link: right_hand_q, position: [0.0125, 0.0081, 0.0], normal: [0, 1, 0], max_force_n: 10}

# Seed 001's intents as SVH postures. Closing directions are unit vectors in channel space; a mode holds
# the channels it does not name at their ready value.
modes:
  - name: basic
    description: power grasp - thumb opposed to index and middle held side by side
    ready: {Thumb_Opposition: 0.9, Finger_Spread: 0.1}
    closing: {Thumb_Flexion: 1, Index_Finger_Proximal: 1, Index_Finger_Distal: 1, Middle_Finger_Proximal: 1, Middle_Finger_Distal: 1, Ring_Finger: 1, Pinky: 1}
  - name: pinch
    description: precision pinch - index and middle move as one finger against the thumb
    ready: {Thumb_Opposition: 0.75, Finger_Spread: 0.0}
    closing: {Thumb_Flexion: 1, Index_Finger_Proximal: 1, Index_Finger_Distal: 1, Middle_Finger_Proximal: 1, Middle_Finger_Distal: 1}
  - name: wide
    description: fingers spread for wide objects (power sphere, disk)
    ready: {Thumb_Opposition: 0.6, Finger_Spread: 0.5829}
    closing: {Thumb_Flexion: 1, Index_Finger_Proximal: 1, Index_Finger_Distal: 1, Middle_Finger_Proximal: 1, Middle_Finger_Distal: 1, Ring_Finger: 1, Pinky: 1}
  - name: scissor
    description: adduction grip - index and middle close on each other laterally, thumb stays
    ready: {Thumb_Opposition: 0.3, Finger_Spread: 0.5829}
    closing: {Finger_Spread: -1}
  - name: ring
    description: thumb and middle close while the index stays out
    ready: {Thumb_Opposition: 0.9, Finger_Spread: 0.2}
    closing: {Thumb_Flexion: 1, Middle_Finger_Proximal: 1, Middle_Finger_Distal: 1}

# Teleoperation: operator fingers map to the SVH fingertips of the same name (listed for clarity).
operator_fingers: {thumb: thumb, index: index, middle: middle, ring: ring, pinky: pinky}

# Joint-to-joint mapper (seed 000 §II): channel = offset + sum(gain * glove joint), rad per rad.
joint_mapping:
  - {actuator: Thumb_Flexion,          from: {thumb_cmc_flexion: 0.5, thumb_mcp: 0.5, thumb_ip: 0.3}, offset: -0.1}
  - {actuator: Thumb_Opposition,       from: {thumb_cmc_abduction: 1.0}, offset: 0.1}
  - {actuator: Index_Finger_Proximal,  from: {index_mcp: 0.8}, offset: 0.0}
  - {actuator: Index_Finger_Distal,    from: {index_pip: 0.5, index_dip: 0.4}, offset: 0.0}
  - {actuator: Middle_Finger_Proximal, from: {middle_mcp: 0.8}, offset: 0.0}
  - {actuator: Middle_Finger_Distal,   from: {middle_pip: 0.5, middle_dip: 0.4}, offset: 0.0}
  - {actuator: Ring_Finger,            from: {ring_mcp: 0.4, ring_pip: 0.3, ring_dip: 0.2}, offset: 0.0}
  - {actuator: Pinky,                  from: {little_mcp: 0.4, little_pip: 0.3, little_dip: 0.2}, offset: 0.0}
  - {actuator: Finger_Spread,          from: {index_abduction: 1.0, little_abduction: -1.0}, offset: 0.0}

# Pose mapper: predefined poses per taxonomy grasp (rad); grasps not listed follow their mode.
grasp_poses:
  - {grasp: medium_wrap,      mode: basic, open: {}, closed: {Thumb_Flexion: 0.7, Index_Finger_Proximal: 0.7, Index_Finger_Distal: 1.0, Middle_Finger_Proximal: 0.7, Middle_Finger_Distal: 1.0, Ring_Finger: 0.8, Pinky: 0.8}}
  - {grasp: precision_disk,   mode: basic, open: {Finger_Spread: 0.4}, closed: {Thumb_Flexion: 0.35, Index_Finger_Proximal: 0.45, Index_Finger_Distal: 0.3, Middle_Finger_Proximal: 0.45, Middle_Finger_Distal: 0.3, Ring_Finger: 0.4, Pinky: 0.4, Finger_Spread: 0.4}}
  - {grasp: palmar_pinch,     mode: pinch, open: {}, closed: {Thumb_Flexion: 0.45, Index_Finger_Proximal: 0.55, Index_Finger_Distal: 0.35, Middle_Finger_Proximal: 0.55, Middle_Finger_Distal: 0.35}}
  - {grasp: tip_pinch,        mode: ring,  open: {}, closed: {Thumb_Flexion: 0.45, Middle_Finger_Proximal: 0.6, Middle_Finger_Distal: 0.5}}
