# Assisted flight with a real DJI/Ryze Tello (thesis 5.2.2 and 6.6): the operator flies
# with the keyboard (or a joystick); the Tello's video feeds the thesis' vision chain (key images,
# SIFT, matching, five-point, triangulation, ball pivoting) into the OctoMap; the assisted
# controller checks every commanded direction against the map and stops with an alert before an
# obstacle, until the operator resets (key c). graphs/eval_assisted.yaml is the same pipeline in
# the simulator.
#
#   dfg run graphs/tello_assisted.yaml                 # on the Tello's Wi-Fi (192.168.10.1)
#
# Step by step, calibration and safety: nodes/tello/README.md, "Fly it on a Tello".
# CALIBRATION: tello.calibration below is an EXAMPLE (another drone's camera); calibrate yours
# with dfg-calibrate and point it at your file (a relative path is looked up next to this file):
#   dfg run graphs/tello_assisted.yaml --set tello.calibration=/home/me/my_tello.yaml
# The operator's terminal shows the controller's alerts (obstacle: hold until reset) and the
# drone's (link lost, video lost, battery low, calibration mismatch) and rings the bell.
graph: tello_assisted
description: operator -> assisted controller (map queries from the Tello's video) -> Tello
clock: wall
on_error: drop
nodes:
  teleop:
    type: teleop
    params: {device: keyboard, rate_hz: 20, max_speed_xy: 0.5, max_speed_z: 0.4, max_yaw_rate_deg: 45}
    inputs:
      state: controller/state
      drone_status: tello/status
  tello:
    type: tello
    params:
      drone_ip: 192.168.10.1
      rc_rate_hz: 20
      cmd_timeout_s: 0.5
      battery_land_percent: 15
      max_speed_xy: 1.0        # the speed stick value 100 gives: measure it on your drone
      max_speed_z: 1.0
      max_yaw_rate_deg: 100
      video: true
      encoding: gray           # SIFT works on gray; decoding straight to gray skips a conversion
      calibration: calibration/tello_example.yaml   # EXAMPLE: replace with your drone's file
      video_timeout_s: 1.0
      # 640x480: SIFT (1000 features) took 124 ms there against 284 ms at the full 960x720 in
      # one side-by-side run on the 2-core EPYC VM (busy); intrinsics are scaled with the frames.
      image_scale: 0.6667
    inputs:
      cmd: controller/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: tello/imu, queue: 64}, height: {from: tello/height, queue: 16}}
  # --- the vision chain, as in graphs/collision_avoidance.yaml (table 6.2 parameters) ---
  gate:
    type: key_image_gate
    inputs:
      image: {from: tello/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    # B_min 0.2 m. The Tello's state (the pose) is reported to come at about 10 Hz (not measured
    # here; fake_tello.py sends 10 Hz), not the AR.Drone's 170: a
    # frame is placed between two poses up to 0.3 s apart (0.1 s, the default, drops most).
    params: {min_baseline: 0.2, max_pose_gap_s: 0.3}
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
    # HR_max 0.15 and d_crit 2 m: the thesis' outdoor values (6.6). The baseline motion (up and
    # down while the operator gives no command) makes the key images that fill the map; +-0.25 m
    # commanded for B_min = 0.2 m of real motion (check `gate` key images in the metrics and
    # raise it if the Tello lags more). An empty map for max_empty_s = 5 s holds every motion
    # command (hover_failsafe): hover facing a textured scene first.
    params: {mode: assisted, hr_max: 0.15, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.25, assisted_baseline: true, max_empty_s: 5.0}
    inputs:
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      operator_cmd: {from: teleop/cmd, queue: 4, policy: drop_oldest}
      reset: teleop/reset
    clients: {map: query/collision_check}
