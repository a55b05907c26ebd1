# Thesis 6.6, table 6.4 row 2: the uncovered pylon, orange with a few black letters (50 %).
# Assisted flight outdoors: the scripted operator flies straight at the obstacle from 5 m at
# 0.5 m/s (published on operator_cmd; the assisted controller gates it and sends cmd). Without
# a stop the drone touches the pylon about 9.5 s after the operator starts.
scene: assisted_weak_pylon
description: approach a weakly textured pylon from 5 m at 0.5 m/s (thesis 6.6)
duration: 25
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.5, 0.3, 1.0], ambient: 0.45}
objects:
  - name: ground
    type: ground
    texture: {kind: noise, color: [96, 116, 70], contrast: 0.5, scale: 4}
  - name: pylon
    type: cylinder
    position: [5.3, 0, 0]       # surface 5 m ahead
    radius: 0.3
    radius_top: 0.15
    height: 1.8
    texture: {kind: weak, color: [236, 110, 30], color2: [20, 20, 20], text: "AIR"}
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
