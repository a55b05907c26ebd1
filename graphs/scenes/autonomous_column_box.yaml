# Experiment 4 on a room nothing was tuned on: a column beside a box, 2 m ahead, blocking the way
# forward together (the column's 30 cm and the box's 60 cm leave no gap the drone fits through);
# the drone has to pass left of the column or right of the box. The pylons room's printed walls.
#
# Frame S: x forward from the start, y left, z up (m). An object's position is its foot point.
scene: column_box
description: a column beside a box 2 m ahead, printed walls (experiment 4, a scene of its own)
duration: 60
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}
  # the column's surface 2.0 m ahead, its axis 0.2 m left of the start line
  - name: column
    type: cylinder
    position: [2.15, 0.2, 0]
    radius: 0.15
    height: 2.6
    texture: {kind: rich}
  # the box 0.25 m right of the column: 2.0-2.4 m ahead, from 0.1 to 0.7 m right
  - name: box
    type: box
    position: [2.2, -0.4, 0]
    size: [0.4, 0.6, 1.6]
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
