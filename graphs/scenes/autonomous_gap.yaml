# Experiment 4 on a room nothing was tuned on: two boxes 2 m ahead with a 0.9 m gap between them
# on the start line, which the drone (0.5 m across) fits through with 0.2 m to spare each side,
# and wider ways around them (1.6 m to each wall). The pylons room's printed walls.
#
# Frame S: x forward from the start, y left, z up (m). An object's position is its foot point.
scene: gap
description: two boxes 2 m ahead with a gap the drone fits through (experiment 4, a scene of its own)
duration: 60
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}
  # 2.0-2.4 m ahead; the left one from 0.45 to 1.45 m left, the right one mirrored
  - name: box_left
    type: box
    position: [2.2, 0.95, 0]
    size: [0.4, 1.0, 1.8]
    texture: {kind: rich}
  - name: box_right
    type: box
    position: [2.2, -0.95, 0]
    size: [0.4, 1.0, 1.8]
    texture: {kind: rich}
  - name: back_wall
    type: wall
    position: [9, 0, 0]
    yaw_deg: 90
    size: [12, 4]
    texture: {kind: rich, scale: 2}
  - name: left_wall
    type: wall
    position: [3, 5, 0]
    yaw_deg: 180
    size: [14, 4]
    texture: {kind: rich, scale: 2}
  - name: right_wall
    type: wall
    position: [3, -5, 0]
    size: [14, 4]
    texture: {kind: rich, scale: 2}
