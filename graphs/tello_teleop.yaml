# Manual flight of a real DJI/Ryze Tello over SDK 2.0, keyboard or joystick.
#
# NO COLLISION AVOIDANCE here: graphs/tello_assisted.yaml adds the vision chain on the Tello's
# video and the assisted controller. This graph is for flying by hand and for recording a
# chessboard video for the camera calibration (nodes/tello/README.md, "Fly it on a Tello"):
#   dfg run graphs/tello_teleop.yaml --set tello.record_video=chessboard.h264 --duration 60
# What protects the drone here: the tello node hovers when no command came for cmd_timeout_s,
# lands when the battery is low and when the graph stops, and reports link and video loss, which
# teleop shows and rings.
#
# Step by step:
#   1. Switch the Tello on and join its Wi-Fi (TELLO-xxxxxx); the drone is 192.168.10.1.
#   2. Run in a terminal (the keyboard is read from it):   dfg run graphs/tello_teleop.yaml
#      The tello node sends `command` until the drone answers ok (status "connected").
#   3. Keys: t take-off, w/s forward/back, a/d left/right, r/f up/down, q/e yaw, space hover,
#      l land, x EMERGENCY (motors off). Keys act while held (auto-repeat).
#   4. A joystick instead: --set teleop.device=joystick (teleop.joystick_path=/dev/input/js0).
#   5. Ctrl-C (or --duration) ends the run: rc 0 0 0 0, then land (tello.land_on_stop).
# Without a drone: tools/fake_tello.py answers on loopback (see nodes/tello/README.md).
graph: tello_teleop
description: operator -> Tello over SDK 2.0 (manual flight, no collision avoidance; video recordable)
clock: wall
on_error: drop
nodes:
  teleop:
    type: teleop
    params: {device: keyboard, rate_hz: 20, max_speed_xy: 0.5, max_speed_z: 0.4, max_yaw_rate_deg: 45}
    inputs:
      drone_status: tello/status   # link lost, battery low: shown and rung
  tello:
    type: tello
    params:
      drone_ip: 192.168.10.1
      rc_rate_hz: 20
      cmd_timeout_s: 0.5
      battery_land_percent: 15
      max_speed_xy: 1.0
      max_speed_z: 1.0
      max_yaw_rate_deg: 100
    inputs:
      cmd: teleop/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: tello/imu, queue: 64}}
