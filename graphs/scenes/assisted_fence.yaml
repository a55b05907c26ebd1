# Beyond the thesis: a fence of 4 cm steel bars 12 cm apart (25 bars, 2.9 m wide, 1.8 m tall), 5 m
# ahead on a lawn, a hedge 20 m behind: thin, bare and repetitive, never flown in the thesis.
# Nothing of the pipeline was set on this scene. Assisted flight: the scripted operator flies
# straight at it from 5 m at 0.5 m/s (the drone at 1.0 m, below the bars' tops).
scene: assisted_fence
description: approach a fence of 4 cm bars from 5 m at 0.5 m/s (thin obstacle, not in the thesis)
duration: 25
drone:
  position: [0, 0, 1.0]
  yaw_deg: 0
light: {direction: [0.5, 0.3, 1.0], ambient: 0.45}
objects:
  - name: lawn
    type: ground
    texture: {kind: noise, color: [96, 116, 70], contrast: 0.5, scale: 4}
  - {name: bar_00, type: cylinder, position: [5.02, -1.44, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_01, type: cylinder, position: [5.02, -1.32, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_02, type: cylinder, position: [5.02, -1.20, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_03, type: cylinder, position: [5.02, -1.08, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_04, type: cylinder, position: [5.02, -0.96, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_05, type: cylinder, position: [5.02, -0.84, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_06, type: cylinder, position: [5.02, -0.72, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_07, type: cylinder, position: [5.02, -0.60, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_08, type: cylinder, position: [5.02, -0.48, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_09, type: cylinder, position: [5.02, -0.36, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_10, type: cylinder, position: [5.02, -0.24, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_11, type: cylinder, position: [5.02, -0.12, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_12, type: cylinder, position: [5.02, 0.00, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_13, type: cylinder, position: [5.02, 0.12, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_14, type: cylinder, position: [5.02, 0.24, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_15, type: cylinder, position: [5.02, 0.36, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_16, type: cylinder, position: [5.02, 0.48, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_17, type: cylinder, position: [5.02, 0.60, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_18, type: cylinder, position: [5.02, 0.72, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_19, type: cylinder, position: [5.02, 0.84, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_20, type: cylinder, position: [5.02, 0.96, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_21, type: cylinder, position: [5.02, 1.08, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_22, type: cylinder, position: [5.02, 1.20, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_23, type: cylinder, position: [5.02, 1.32, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
  - {name: bar_24, type: cylinder, position: [5.02, 1.44, 0], radius: 0.02, height: 1.8,
     texture: {kind: bare, color: [40, 44, 46]}}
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
