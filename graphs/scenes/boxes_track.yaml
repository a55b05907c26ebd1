# Drift evaluation (tools/eval/drift.py): the sway track's motion (forward at 0.3 m/s with
# sideways sway and bobbing, 60 s) flown over a row of crates and tables of 0.3 to 0.75 m,
# so that the altimeter's reading jumps by their height each time the drone passes over one
# (an altitude fusion must take those jumps for new surfaces, not for climbs and descents).
scene: boxes_track
description: the sway track's motion over a row of crates and tables (altimeter steps)
duration: 60
drone:
  position: [0, 0, 1.3]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}
  - name: end_wall
    type: wall
    position: [30, 0, 0]
    yaw_deg: 90
    size: [14, 5]
    texture: {kind: rich, scale: 2}
  - {name: crate_1, type: box, position: [2.5, 0.3, 0], size: [1.0, 1.2, 0.45], texture: {kind: rich}}
  - {name: table_1, type: box, position: [5.5, -0.4, 0], size: [1.6, 1.0, 0.75], texture: {kind: weak}}
  - {name: crate_2, type: box, position: [8.0, 0.0, 0], size: [0.8, 0.8, 0.3], texture: {kind: rich}}
  - {name: crate_3, type: box, position: [10.5, 0.5, 0], size: [1.2, 1.2, 0.6], texture: {kind: rich}}
  - {name: table_2, type: box, position: [13.5, -0.3, 0], size: [2.0, 1.2, 0.75], texture: {kind: weak}}
  - {name: crate_4, type: box, position: [16.0, 0.2, 0], size: [1.0, 1.0, 0.4], texture: {kind: rich}}
operator:
  mode: direct
  rate_hz: 20
  start: 1.0
  repeat_period: 6.0
  commands:                  # as graphs/scenes/sway_track.yaml
    - {t: 0.0, vx: 0.3, vy: 0.8, vz: 0.3}
    - {t: 1.0, vx: 0.3, vy: 0.8, vz: -0.3}
    - {t: 1.5, vx: 0.3, vy: -0.8, vz: -0.3}
    - {t: 2.0, vx: 0.3, vy: -0.8, vz: 0.3}
    - {t: 3.0, vx: 0.3, vy: -0.8, vz: -0.3}
    - {t: 4.0, vx: 0.3, vy: -0.8, vz: 0.3}
    - {t: 4.5, vx: 0.3, vy: 0.8, vz: 0.3}
    - {t: 5.0, vx: 0.3, vy: 0.8, vz: -0.3}
