# Manual flight of a real Parrot AR.Drone 2.0, keyboard or gamepad, no collision avoidance; also
# the way to record the chessboard video for the camera calibration (no calibration needed here):
#
#   dfg run graphs/ar_drone2_teleop.yaml --set drone.record_video=chessboard.h264
#   (drone on the ground or in the hand, motors off; move the board in front of the camera)
#   dfg-calibrate chessboard.h264 -o graphs/calibration/ardrone2_front.yaml --board 9x6 --square 0.025
#
# Keys: t take-off, w/s forward/back, a/d left/right, r/f up/down, q/e yaw, space hover, l land,
# x EMERGENCY (motors off). The drone node hovers when no command came for cmd_timeout_s, lands
# when the battery is low and when the graph stops, and reports link loss (shown and rung).
graph: ar_drone2_teleop
description: operator -> AR.Drone 2.0 (manual flight; video recorded on request)
clock: wall
on_error: drop
nodes:
  teleop:
    type: teleop
    params: {device: keyboard, rate_hz: 20, max_speed_xy: 0.5, max_speed_z: 0.4, max_yaw_rate_deg: 45}
    inputs:
      drone_status: drone/status
  drone:
    type: ar_drone2
    params:
      drone_ip: 192.168.1.1
      record_video: ""       # e.g. chessboard.h264: the H.264 stream for dfg-calibrate
      cmd_timeout_s: 0.5
      battery_land_percent: 20
      max_speed_xy: 1.0
      max_speed_z: 0.7
      max_yaw_rate_deg: 100
    inputs:
      cmd: teleop/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: drone/imu, queue: 256}}
