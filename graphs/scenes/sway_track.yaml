# Experiment 6 of the evaluation (thesis 6.2/6.3, table 6.1, figure 6.5): relative motion
# between key images at baselines B_min 0.1 to 1.0 m. The simulator flies the drone itself
# (direct operator): 0.3 m/s forward while swaying sideways (+-0.8 m/s, 3 s each way, centred on the
# track: about 2 m peak to peak after the velocity lag) and bobbing (+-0.3 m/s, 1 s each way), so that the
# key-image gate's sideways or vertical baseline reaches every B_min of the experiment. Printed
# posts every 4 m, 2.6 m left and right of the track, and a printed wall at the end give the
# matches. tools/eval/localization.py flies it (graphs/eval_localization.yaml). The posts were
# written by a loop (x = 3 + 4 k, k < 12, alternately left and right).
scene: sway_track
description: forward flight with sideways sway and bobbing past printed posts (relative motion, thesis 6.3)
duration: 60
drone:
  position: [0, 0, 1.2]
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

  - name: post_00
    type: cylinder
    position: [3, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_01
    type: cylinder
    position: [7, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_02
    type: cylinder
    position: [11, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_03
    type: cylinder
    position: [15, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_04
    type: cylinder
    position: [19, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_05
    type: cylinder
    position: [23, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_06
    type: cylinder
    position: [27, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_07
    type: cylinder
    position: [31, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_08
    type: cylinder
    position: [35, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_09
    type: cylinder
    position: [39, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_10
    type: cylinder
    position: [43, 2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_11
    type: cylinder
    position: [47, -2.6, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
operator:
  mode: direct
  rate_hz: 20
  start: 1.0
  repeat_period: 6.0
  commands:                  # sway centred on the track: 1.5 s left, 3 s right, 1.5 s left
    - {t: 0.0, vx: 0.3, vy: 0.8, vz: 0.3}
    - {t: 1.0, vx: 0.3, vy: 0.8, vz: -0.3}
    - {t: 1.5, vx: 0.3, vy: -0.8, vz: -0.3}
    - {t: 2.0, vx: 0.3, vy: -0.8, vz: 0.3}
    - {t: 3.0, vx: 0.3, vy: -0.8, vz: -0.3}
    - {t: 4.0, vx: 0.3, vy: -0.8, vz: 0.3}
    - {t: 4.5, vx: 0.3, vy: 0.8, vz: 0.3}
    - {t: 5.0, vx: 0.3, vy: 0.8, vz: -0.3}
