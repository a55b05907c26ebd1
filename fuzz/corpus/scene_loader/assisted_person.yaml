# Thesis 6.6, table 6.4 row 3: a person as the obstacle (80 % success in the thesis).
# Assisted flight outdoors: the scripted operator flies straight at the person from 5 m at
# 0.5 m/s (published on operator_cmd; the assisted controller gates it and sends cmd).
scene: assisted_person
description: approach a person from 5 m at 0.5 m/s (thesis 6.6)
duration: 25
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.5, 0.3, 1.0], ambient: 0.45}
objects:
  - name: ground
    type: ground
    texture: {kind: noise, color: [96, 116, 70], contrast: 0.5, scale: 4}
  - name: person
    type: person
    position: [5.2, 0, 0]       # chest about 5 m ahead
    yaw_deg: 180                # facing the drone
    height: 1.75
    texture: {kind: shirt, color: [170, 40, 40]}
  - name: hedge
    type: wall
    position: [25, 0, 0]
    yaw_deg: 90
    size: [40, 3]
    texture: {kind: noise, color: [60, 90, 50], contrast: 0.6, scale: 3}
operator:
  mode: assisted
  rate_hz: 10
  commands:
    - {t: 0.0, hover: true}
    - {t: 2.0, vx: 0.5}
    - {t: 22.0, hover: true}
