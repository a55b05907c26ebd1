# Assisted flight of a real Parrot AR.Drone 2.0 (the thesis' drone and experiment, 6.1 and 6.6):
# the operator flies with the keyboard or a gamepad; every command is checked against the map
# that the thesis' pipeline builds from the drone's own camera and navdata, and an unsafe one is
# replaced by hover plus an alert (bell) until the operator resets (key c).
#
# Step by step (nodes/ar_drone2/README.md, "Fly it", says more):
#   1. Calibrate the camera once: record a chessboard video with graphs/ar_drone2_teleop.yaml
#      (--set drone.record_video=chessboard.h264), then
#        dfg-calibrate chessboard.h264 -o graphs/calibration/ardrone2_front.yaml --board 9x6 --square 0.025
#      This graph reads graphs/calibration/ardrone2_front.yaml (drone.calibration) and refuses to start
#      without it.
#   2. Switch the drone on, join its Wi-Fi (ardrone2_xxxxxx); the drone is 192.168.1.1.
#   3. Run in a terminal (the keyboard is read from it):  dfg run graphs/ar_drone2_assisted.yaml
#      Status "connected" once navdata arrives. Keys: t take-off, w/s forward/back, a/d left/right,
#      r/f up/down, q/e yaw, space hover, c reset after an alert, l land, x EMERGENCY (motors off).
#   4. Ctrl-C ends the run: hover, then land (drone.land_on_stop).
# Safety without the map: the drone node hovers when no command came for cmd_timeout_s, lands
# when the battery is low, and reports link loss (teleop shows and rings it); with no navdata the
# map gets no key images and the controller's stale-map fail-safe hovers.
graph: ar_drone2_assisted
description: operator -> assisted controller (thesis 5.2.2) -> AR.Drone 2.0, thesis pipeline on its video
clock: wall
on_error: drop
nodes:
  teleop:
    type: teleop
    params: {device: keyboard, rate_hz: 20, max_speed_xy: 0.5, max_speed_z: 0.4, max_yaw_rate_deg: 45}
    inputs:
      state: controller/state        # assisted-flight alerts: shown and rung
      drone_status: drone/status     # link lost, battery low, emergency
  drone:
    type: ar_drone2
    params:
      drone_ip: 192.168.1.1
      calibration: calibration/ardrone2_front.yaml   # relative to this folder (dfg-calibrate's output)
      encoding: gray                     # SIFT works on gray; a third of the bytes
      video_fps: 10                      # the thesis' rate (6.1)
      navdata_demo: true                 # the demo option at 15 Hz (false: all options, ~200 Hz)
      at_period_s: 0.03
      cmd_timeout_s: 0.5
      link_timeout_s: 1.0
      battery_land_percent: 20
      max_speed_xy: 1.0      # m/s at full tilt (max_tilt_deg): check on your drone
      max_speed_z: 0.7
      max_yaw_rate_deg: 100
      max_tilt_deg: 12
    inputs:
      cmd: controller/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: drone/imu, queue: 256}, height: {from: drone/height, queue: 64}}
  gate:
    type: key_image_gate
    inputs:
      image: {from: drone/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 512}
    # B_min 0.2 m (table 6.2). Navdata demo comes at 15 Hz (67 ms apart, more with Wi-Fi jitter),
    # not the thesis' 170 Hz: a frame is placed between two poses up to 0.2 s apart (the default
    # 0.1 s would drop frames after every late packet).
    params: {min_baseline: 0.2, max_pose_gap_s: 0.2}
  sift:
    type: sift
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_features: 1000}
  matcher:
    type: matcher
    inputs: {features: sift/features}
  five_point:
    type: five_point
    inputs: {matches: matcher/matches}
  triangulator:
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
  bpa:
    type: bpa
    inputs: {cloud: triangulator/cloud}
    params: {rho: 0.3}
  map:
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5]}
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    type: controller
    # the thesis' assisted flight (6.6): HR_max 0.15, d_crit 2 m, the automatic baseline motion
    # of +-0.2 m that keeps key images coming while the operator flies straight or hovers
    params: {mode: assisted, hr_max: 0.15, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.2, assisted_baseline: true, operator_timeout_s: 0.5}
    inputs:
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      operator_cmd: teleop/cmd
      reset: teleop/reset
    clients: {map: query/collision_check}
  log:
    type: flight_log
    inputs:
      estimate: pose/pose
      cmd: controller/cmd
      state: controller/state
    params: {file: ""}
