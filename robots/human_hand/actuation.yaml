# Human hand (right) — the operator's hand as a data glove sees it. Schema: robots/README.md.
# One actuator per joint (the glove's joint angle, rad); coupling is the identity. Lengths scale with
# the operator's hand length (nominal 0.19 m, wrist crease to middle fingertip): --hand-length.
format: telegrasp-actuation/1
name: human_hand
description: Human hand (right), 5 fingers x 4 joints, DH after Cohen et al. eq. 3, Buchholz 1992 segment ratios
urdf: human_hand.urdf
nominal_hand_length_m: 0.19
actuators:
  - {name: thumb_cmc_abduction, unit: rad, min: -0.2, max: 1, max_speed: 10, home: 0}
  - {name: thumb_cmc_flexion, unit: rad, min: -0.3, max: 0.9, max_speed: 10, home: 0}
  - {name: thumb_mcp, unit: rad, min: -0.1, max: 1, max_speed: 10, home: 0}
  - {name: thumb_ip, unit: rad, min: -0.2, max: 1.4, max_speed: 10, home: 0}
  - {name: index_abduction, unit: rad, min: -0.35, max: 0.35, max_speed: 10, home: 0}
  - {name: index_mcp, unit: rad, min: -0.35, max: 1.57, max_speed: 10, home: 0}
  - {name: index_pip, unit: rad, min: 0, max: 1.75, max_speed: 10, home: 0}
  - {name: index_dip, unit: rad, min: 0, max: 1.4, max_speed: 10, home: 0}
  - {name: middle_abduction, unit: rad, min: -0.35, max: 0.35, max_speed: 10, home: 0}
  - {name: middle_mcp, unit: rad, min: -0.35, max: 1.57, max_speed: 10, home: 0}
  - {name: middle_pip, unit: rad, min: 0, max: 1.75, max_speed: 10, home: 0}
  - {name: middle_dip, unit: rad, min: 0, max: 1.4, max_speed: 10, home: 0}
  - {name: ring_abduction, unit: rad, min: -0.35, max: 0.35, max_speed: 10, home: 0}
  - {name: ring_mcp, unit: rad, min: -0.35, max: 1.57, max_speed: 10, home: 0}
  - {name: ring_pip, unit: rad, min: 0, max: 1.75, max_speed: 10, home: 0}
  - {name: ring_dip, unit: rad, min: 0, max: 1.4, max_speed: 10, home: 0}
  - {name: little_abduction, unit: rad, min: -0.35, max: 0.35, max_speed: 10, home: 0}
  - {name: little_mcp, unit: rad, min: -0.35, max: 1.57, max_speed: 10, home: 0}
  - {name: little_pip, unit: rad, min: 0, max: 1.75, max_speed: 10, home: 0}
  - {name: little_dip, unit: rad, min: 0, max: 1.4, max_speed: 10, home: 0}
couplings:
  - {joint: thumb_cmc_abduction, actuator: thumb_cmc_abduction, multiplier: 1.0}
  - {joint: thumb_cmc_flexion, actuator: thumb_cmc_flexion, multiplier: 1.0}
  - {joint: thumb_mcp, actuator: thumb_mcp, multiplier: 1.0}
  - {joint: thumb_ip, actuator: thumb_ip, multiplier: 1.0}
  - {joint: index_abduction, actuator: index_abduction, multiplier: 1.0}
  - {joint: index_mcp, actuator: index_mcp, multiplier: 1.0}
  - {joint: index_pip, actuator: index_pip, multiplier: 1.0}
  - {joint: index_dip, actuator: index_dip, multiplier: 1.0}
  - {joint: middle_abduction, actuator: middle_abduction, multiplier: 1.0}
  - {joint: middle_mcp, actuator: middle_mcp, multiplier: 1.0}
  - {joint: middle_pip, actuator: middle_pip, multiplier: 1.0}
  - {joint: middle_dip, actuator: middle_dip, multiplier: 1.0}
  - {joint: ring_abduction, actuator: ring_abduction, multiplier: 1.0}
  - {joint: ring_mcp, actuator: ring_mcp, multiplier: 1.0}
  - {joint: ring_pip, actuator: ring_pip, multiplier: 1.0}
  - {joint: ring_dip, actuator: ring_dip, multiplier: 1.0}
  - {joint: little_abduction, actuator: little_abduction, multiplier: 1.0}
  - {joint: little_mcp, actuator: little_mcp, multiplier: 1.0}
  - {joint: little_pip, actuator: little_pip, multiplier: 1.0}
  - {joint: little_dip, actuator: little_dip, multiplier: 1.0}
# Fingertip = end of the distal segment (the DH end point of eq. 3); the pad faces +y of the distal link.
fingertips:
  - {name: thumb, link: thumb_link4, position: [0.03002, 0, 0], normal: [0, 1, 0]}
  - {name: index, link: index_link4, position: [0.01843, 0, 0], normal: [0, 1, 0]}
  - {name: middle, link: middle_link4, position: [0.02052, 0, 0], normal: [0, 1, 0]}
  - {name: ring, link: ring_link4, position: [0.02033, 0, 0], normal: [0, 1, 0]}
  - {name: little, link: little_link4, position: [0.01767, 0, 0], normal: [0, 1, 0]}
# The operator gestures of seed 001 §3.2 (opening: all zero; closing: unit directions in joint space).
modes:
  - name: basic
    description: the thumb closes against index and middle held side by side
    ready: {}
    closing: {thumb_cmc_flexion: 1, thumb_mcp: 1, thumb_ip: 1, index_mcp: 0.5, index_pip: 0.5, middle_mcp: 0.5, middle_pip: 0.5}
  - name: pinch
    description: index and middle come together as one finger and close on the thumb
    ready: {}
    closing: {thumb_cmc_flexion: 1, thumb_mcp: 1, index_mcp: 1, index_pip: 1, middle_mcp: 1, middle_pip: 1, index_abduction: -0.3, middle_abduction: 0.3}
  - name: scissor
    description: index and middle close on each other while the thumb stays
    ready: {index_abduction: 0.3, middle_abduction: -0.3}
    closing: {index_abduction: -1, middle_abduction: 1}
  - name: ring
    description: thumb and middle close while the index stays out
    ready: {}
    closing: {thumb_cmc_flexion: 1, thumb_mcp: 1, middle_mcp: 1, middle_pip: 1}
