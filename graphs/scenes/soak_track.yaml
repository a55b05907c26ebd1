# Soak test scene (docs/reliability.md "Soak"): a 1 km straight track past printed posts,
# flown at 0.5 m/s by the simulator itself (direct operator; the controller's commands are
# ignored), with the thesis' up-and-down baseline motion so that key images keep coming. A post
# every 7.5 m, alternately 1.3 m left and right of the track (in view for about 10 m ahead): the
# pipeline keeps matching, triangulating and mapping all the way. 30 minutes of flight cover
# 900 m: the map's volume-of-interest crop is what keeps the map, and the memory, bounded.
# graphs/soak.yaml flies it (turbulence off, so the open-loop track stays straight);
# tools/soak/soak.py runs and plots it. The posts were written by a loop (x = 6 + 7.5 k, k < 134).
scene: soak_track
description: 1 km track past printed posts at 0.5 m/s with up-and-down motion (soak test)
duration: 1800
drone:
  position: [0, 0, 1.2]
  yaw_deg: 0
light: {direction: [0.3, 0.2, 1.0], ambient: 0.5}
objects:
  - name: floor
    type: ground
    texture: {kind: noise, color: [128, 122, 112], contrast: 0.4, scale: 3}

  - name: post_000
    type: cylinder
    position: [6, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_001
    type: cylinder
    position: [13.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_002
    type: cylinder
    position: [21, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_003
    type: cylinder
    position: [28.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_004
    type: cylinder
    position: [36, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_005
    type: cylinder
    position: [43.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_006
    type: cylinder
    position: [51, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_007
    type: cylinder
    position: [58.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_008
    type: cylinder
    position: [66, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_009
    type: cylinder
    position: [73.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_010
    type: cylinder
    position: [81, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_011
    type: cylinder
    position: [88.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_012
    type: cylinder
    position: [96, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_013
    type: cylinder
    position: [103.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_014
    type: cylinder
    position: [111, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_015
    type: cylinder
    position: [118.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_016
    type: cylinder
    position: [126, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_017
    type: cylinder
    position: [133.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_018
    type: cylinder
    position: [141, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_019
    type: cylinder
    position: [148.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_020
    type: cylinder
    position: [156, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_021
    type: cylinder
    position: [163.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_022
    type: cylinder
    position: [171, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_023
    type: cylinder
    position: [178.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_024
    type: cylinder
    position: [186, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_025
    type: cylinder
    position: [193.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_026
    type: cylinder
    position: [201, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_027
    type: cylinder
    position: [208.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_028
    type: cylinder
    position: [216, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_029
    type: cylinder
    position: [223.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_030
    type: cylinder
    position: [231, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_031
    type: cylinder
    position: [238.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_032
    type: cylinder
    position: [246, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_033
    type: cylinder
    position: [253.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_034
    type: cylinder
    position: [261, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_035
    type: cylinder
    position: [268.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_036
    type: cylinder
    position: [276, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_037
    type: cylinder
    position: [283.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_038
    type: cylinder
    position: [291, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_039
    type: cylinder
    position: [298.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_040
    type: cylinder
    position: [306, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_041
    type: cylinder
    position: [313.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_042
    type: cylinder
    position: [321, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_043
    type: cylinder
    position: [328.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_044
    type: cylinder
    position: [336, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_045
    type: cylinder
    position: [343.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_046
    type: cylinder
    position: [351, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_047
    type: cylinder
    position: [358.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_048
    type: cylinder
    position: [366, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_049
    type: cylinder
    position: [373.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_050
    type: cylinder
    position: [381, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_051
    type: cylinder
    position: [388.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_052
    type: cylinder
    position: [396, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_053
    type: cylinder
    position: [403.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_054
    type: cylinder
    position: [411, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_055
    type: cylinder
    position: [418.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_056
    type: cylinder
    position: [426, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_057
    type: cylinder
    position: [433.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_058
    type: cylinder
    position: [441, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_059
    type: cylinder
    position: [448.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_060
    type: cylinder
    position: [456, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_061
    type: cylinder
    position: [463.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_062
    type: cylinder
    position: [471, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_063
    type: cylinder
    position: [478.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_064
    type: cylinder
    position: [486, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_065
    type: cylinder
    position: [493.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_066
    type: cylinder
    position: [501, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_067
    type: cylinder
    position: [508.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_068
    type: cylinder
    position: [516, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_069
    type: cylinder
    position: [523.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_070
    type: cylinder
    position: [531, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_071
    type: cylinder
    position: [538.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_072
    type: cylinder
    position: [546, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_073
    type: cylinder
    position: [553.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_074
    type: cylinder
    position: [561, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_075
    type: cylinder
    position: [568.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_076
    type: cylinder
    position: [576, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_077
    type: cylinder
    position: [583.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_078
    type: cylinder
    position: [591, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_079
    type: cylinder
    position: [598.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_080
    type: cylinder
    position: [606, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_081
    type: cylinder
    position: [613.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_082
    type: cylinder
    position: [621, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_083
    type: cylinder
    position: [628.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_084
    type: cylinder
    position: [636, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_085
    type: cylinder
    position: [643.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_086
    type: cylinder
    position: [651, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_087
    type: cylinder
    position: [658.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_088
    type: cylinder
    position: [666, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_089
    type: cylinder
    position: [673.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_090
    type: cylinder
    position: [681, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_091
    type: cylinder
    position: [688.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_092
    type: cylinder
    position: [696, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_093
    type: cylinder
    position: [703.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_094
    type: cylinder
    position: [711, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_095
    type: cylinder
    position: [718.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_096
    type: cylinder
    position: [726, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_097
    type: cylinder
    position: [733.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_098
    type: cylinder
    position: [741, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_099
    type: cylinder
    position: [748.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_100
    type: cylinder
    position: [756, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_101
    type: cylinder
    position: [763.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_102
    type: cylinder
    position: [771, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_103
    type: cylinder
    position: [778.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_104
    type: cylinder
    position: [786, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_105
    type: cylinder
    position: [793.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_106
    type: cylinder
    position: [801, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_107
    type: cylinder
    position: [808.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_108
    type: cylinder
    position: [816, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_109
    type: cylinder
    position: [823.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_110
    type: cylinder
    position: [831, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_111
    type: cylinder
    position: [838.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_112
    type: cylinder
    position: [846, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_113
    type: cylinder
    position: [853.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_114
    type: cylinder
    position: [861, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_115
    type: cylinder
    position: [868.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_116
    type: cylinder
    position: [876, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_117
    type: cylinder
    position: [883.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_118
    type: cylinder
    position: [891, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_119
    type: cylinder
    position: [898.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_120
    type: cylinder
    position: [906, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_121
    type: cylinder
    position: [913.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_122
    type: cylinder
    position: [921, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_123
    type: cylinder
    position: [928.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_124
    type: cylinder
    position: [936, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_125
    type: cylinder
    position: [943.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_126
    type: cylinder
    position: [951, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_127
    type: cylinder
    position: [958.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_128
    type: cylinder
    position: [966, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_129
    type: cylinder
    position: [973.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_130
    type: cylinder
    position: [981, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_131
    type: cylinder
    position: [988.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_132
    type: cylinder
    position: [996, 1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
  - name: post_133
    type: cylinder
    position: [1003.5, -1.3, 0]
    radius: 0.3
    height: 2.5
    texture: {kind: rich}
operator:
  mode: direct
  rate_hz: 20
  start: 1.0
  repeat_period: 3.0          # as graphs/scenes/emerging_obstacle_wide.yaml: B_min 0.2 m
  commands:                   # is reached about once per half period
    - {t: 0.0, vx: 0.5, vz: 0.5}
    - {t: 1.5, vx: 0.5, vz: -0.5}
