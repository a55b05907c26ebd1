# Beyond the thesis: a thin obstacle it did not fly at. A 10 cm painted lamp post, 3.5 m tall,
# 5 m ahead in a street (a house front 20 m behind it): two edges against the background and
# hardly any texture on the post itself. Nothing of the pipeline was set on this scene.
# Assisted flight: the scripted operator flies straight at it from 5 m at 0.5 m/s.
scene: assisted_lamp_post
description: approach a 10 cm lamp post from 5 m at 0.5 m/s (thin obstacle, not in the thesis)
duration: 25
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.4, 0.3, 1.0], ambient: 0.45}
objects:
  - name: pavement
    type: ground
    texture: {kind: noise, color: [120, 118, 112], contrast: 0.45, scale: 3}
  - name: lamp_post
    type: cylinder
    position: [5.05, 0, 0]       # surface 5 m ahead
    radius: 0.05
    height: 3.5
    texture: {kind: bare, color: [70, 78, 72]}
  - name: house
    type: wall
    position: [25, 0, 0]
    yaw_deg: 90
    size: [30, 8]
    texture: {kind: rich}
operator:
  mode: assisted
  rate_hz: 10
  commands:
    - {t: 0.0, hover: true}
    - {t: 2.0, vx: 0.5}
    - {t: 22.0, hover: true}
