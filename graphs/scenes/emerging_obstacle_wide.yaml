# Evaluation variant of graphs/scenes/emerging_obstacle.yaml (identical objects, t0 = 8 s): the
# up-and-down flight at 0.5 m/s with a 3 s period centred on the start altitude (commanded
# +-0.375 m) instead of 2 s (+-0.25 m commanded, about 0.32 m peak to peak flown after the drone's
# velocity lag), so that B_min 0.2 and 0.3 m produce key images regularly, as in the thesis
# (table 6.3 needs several key images per second of flight at B_min 0.3 m).
scene: emerging_obstacle_wide
description: obstacle appearing 1.75 m ahead of a drone moving up and down (thesis 6.4.2, figure 6.8)
duration: 20
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}
  - name: obstacle
    type: box
    position: [2.0, 0, 0]       # 0.5 m deep: its front face is 1.75 m ahead
    size: [0.5, 0.8, 1.8]
    texture: {kind: rich, scale: 0.9}
    appear_at: 8.0
  - name: back_wall
    type: wall
    position: [7, 0, 0]
    yaw_deg: 90
    size: [10, 4]
    # a photograph (TUM RGB-D frame, CC BY 4.0) loaded at run time from ../shared/data when present;
    # the procedural print texture otherwise
    texture: {kind: photo, file: tum_rgbd_fr3_long_office_household_keyframes/rgb/1341847980.722988.png, scale: 5}
  - name: left_wall
    type: wall
    position: [2, 4, 0]
    yaw_deg: 180
    size: [12, 4]
  - name: right_wall
    type: wall
    position: [2, -4, 0]
    size: [12, 4]
operator:
  mode: direct
  rate_hz: 20
  start: 1.0
  repeat_period: 3.0
  commands:
    - {t: 0.0, vz: -0.5}
    - {t: 0.75, vz: 0.5}
    - {t: 2.25, vz: -0.5}
