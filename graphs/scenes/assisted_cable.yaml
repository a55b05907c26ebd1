# Beyond the thesis: a cable of 2 cm strung at the drone's height between two posts 5 m apart,
# 5 m ahead over a lawn, a hedge 20 m behind: one thin horizontal edge pair, no texture on it.
# A vertical post is seen through a sideways baseline motion, a horizontal cable through an
# up-and-down one (nodes/controller/README.md, "Baseline axis"). Nothing of the pipeline was set
# on this scene. Assisted flight: the scripted operator flies straight at it from 5 m at 0.5 m/s.
scene: assisted_cable
description: approach a 2 cm cable at the drone's height from 5 m at 0.5 m/s (thin obstacle, not in the thesis)
duration: 25
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.5, 0.3, 1.0], ambient: 0.45}
objects:
  - name: lawn
    type: ground
    texture: {kind: noise, color: [96, 116, 70], contrast: 0.5, scale: 4}
  - name: post_left
    type: cylinder
    position: [5.01, 2.5, 0]
    radius: 0.04
    height: 1.6
    texture: {kind: bare, color: [90, 80, 70]}
  - name: post_right
    type: cylinder
    position: [5.01, -2.5, 0]
    radius: 0.04
    height: 1.6
    texture: {kind: bare, color: [90, 80, 70]}
  - name: cable
    type: frame
    position: [5.01, 0, 0]       # surface 5 m ahead
    beam_radius: 0.01
    beams: [[0, -2.5, 1.0, 0, 2.5, 1.0]]
    texture: {kind: bare, color: [30, 30, 32]}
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
