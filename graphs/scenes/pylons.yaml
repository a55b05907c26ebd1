# Thesis 6.5 (autonomous flight): two inflatable pylons covered with newspaper, 2 m in front of
# the drone's start point, side by side so that the drone cannot pass between them; the
# controller must guide it sideways past them. Indoors: a floor and the walls of a large room,
# "a cluttered environment" (thesis 6.5): the walls carry print (posters, shelves, the lab's
# clutter), so that the camera sees texture when it looks past the pylons. With bare walls
# (a first version: faint noise) the key images beside the pylons had 1-2 SIFT features, no
# map came for tens of seconds and the controller hovered on its stale-map fail-safe.
# This is drone_source's built-in default scene (embedded at build time).
#
# Frame S: x forward from the start, y left, z up (m). An object's position is its foot point.
scene: pylons
description: two newspaper-covered pylons 2 m ahead (thesis 6.5, figure 6.9)
duration: 40
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}
  # pylon surfaces 2.0 m ahead of the start (radius 0.3 at the foot, 0.15 at the top)
  - name: pylon_left
    type: cylinder
    position: [2.3, 0.32, 0]
    radius: 0.3
    radius_top: 0.15
    height: 1.8
    texture: {kind: rich}
  - name: pylon_right
    type: cylinder
    position: [2.3, -0.32, 0]
    radius: 0.3
    radius_top: 0.15
    height: 1.8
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
