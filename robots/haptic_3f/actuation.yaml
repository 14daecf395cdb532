# Three-finger haptic master — operator input (thimble positions) and force output. Schema: robots/README.md.
# Actuators are the thimble coordinates in the base frame relative to each finger's workspace centre (m);
# the coupling is the identity. max_force_n is the Cartesian force each finger renders continuously
# (an assumed 3 N for a desktop exoskeleton-class device; set it to your device's datasheet value).
format: telegrasp-actuation/1
name: haptic_3f
description: 3-finger haptic master (thumb, index, middle thimbles; Cartesian force per finger)
urdf: haptic_3f.urdf
actuators:
  - {name: thumb_x, unit: m, min: -0.0450, max: 0.0450, max_speed: 2.0, home: 0}
  - {name: thumb_y, unit: m, min: -0.0400, max: 0.0400, max_speed: 2.0, home: 0}
  - {name: thumb_z, unit: m, min: -0.0400, max: 0.0400, max_speed: 2.0, home: 0}
  - {name: index_x, unit: m, min: -0.0450, max: 0.0450, max_speed: 2.0, home: 0}
  - {name: index_y, unit: m, min: -0.0450, max: 0.0450, max_speed: 2.0, home: 0}
  - {name: index_z, unit: m, min: -0.0400, max: 0.0400, max_speed: 2.0, home: 0}
  - {name: middle_x, unit: m, min: -0.0450, max: 0.0450, max_speed: 2.0, home: 0}
  - {name: middle_y, unit: m, min: -0.0450, max: 0.0450, max_speed: 2.0, home: 0}
  - {name: middle_z, unit: m, min: -0.0400, max: 0.0400, max_speed: 2.0, home: 0}
couplings:
  - {joint: thumb_x, actuator: thumb_x, multiplier: 1.0}
  - {joint: thumb_y, actuator: thumb_y, multiplier: 1.0}
  - {joint: thumb_z, actuator: thumb_z, multiplier: 1.0}
  - {joint: index_x, actuator: index_x, multiplier: 1.0}
  - {joint: index_y, actuator: index_y, multiplier: 1.0}
  - {joint: index_z, actuator: index_z, multiplier: 1.0}
  - {joint: middle_x, actuator: middle_x, multiplier: 1.0}
  - {joint: middle_y, actuator: middle_y, multiplier: 1.0}
  - {joint: middle_z, actuator: middle_z, multiplier: 1.0}
fingertips:
  - {name: thumb, link: thumb_thimble, position: [0, 0, 0], normal: [0, 0, -1], max_force_n: 3.0, workspace: {min: [-0.0450, -0.0800, -0.0400], max: [0.0450, 0.0000, 0.0400]}}
  - {name: index, link: index_thimble, position: [0, 0, 0], normal: [0, 0, -1], max_force_n: 3.0, workspace: {min: [-0.0700, 0.0050, -0.0400], max: [0.0200, 0.0950, 0.0400]}}
  - {name: middle, link: middle_thimble, position: [0, 0, 0], normal: [0, 0, -1], max_force_n: 3.0, workspace: {min: [-0.0200, 0.0050, -0.0400], max: [0.0700, 0.0950, 0.0400]}}
modes:
  - name: basic
    description: the thumb closes against index and middle held side by side (d0 falls, d1 steady)
    ready: {}
    closing: {thumb_y: 1, index_y: -1, middle_y: -1}
  - name: pinch
    description: index and middle come together as one finger and close on the thumb
    ready: {}
    closing: {thumb_y: 1, index_y: -1, middle_y: -1, index_x: 0.5, middle_x: -0.5}
  - name: scissor
    description: index and middle close on each other while the thumb stays (d1 falls)
    ready: {index_x: -0.02, middle_x: 0.02}
    closing: {index_x: 1, middle_x: -1}
  - name: ring
    description: thumb and middle close while the index stays out (d3 falls, d2 steady)
    ready: {}
    closing: {thumb_y: 1, thumb_x: 0.3, middle_y: -1}
