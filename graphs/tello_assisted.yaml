# Assisted flight with a real DJI/Ryze Tello (thesis 5.2.2, issue 9): the operator flies with the
# keyboard (or a joystick), the assisted controller checks every commanded direction against the
# occupancy map and stops/alerts before obstacles, the tello node turns its commands into the
# Tello's `rc` and its state into navdata for the pose integrator.
#
# VIDEO PENDING: the tello node does not decode the Tello's H.264 stream yet; its `image` output
# is declared but publishes nothing. The vision chain (key_image_gate ... bpa) is wired as in
# graphs/collision_avoidance.yaml only because map/cloud is a required input (the map query
# cannot be wired without it); it stays idle, the map stays EMPTY and the controller can never
# see an obstacle. Its "map stayed empty" fail-safe is therefore switched off (max_empty_s), or
# the drone would only hover. Until video works this is teleoperation through the controller's
# other fail-safes (operator timeout, bad input) and the tello node's own (hover on command
# timeout, battery-low landing, link loss alert on tello/status, shown to the operator by teleop).
# The camera model for the vision chain (calibration file) is pending too.
#
# Step by step:
#   1. Switch the Tello on and join its Wi-Fi (TELLO-xxxxxx); the drone is 192.168.10.1.
#   2. Run this in a terminal (the keyboard is read from it):
#        dfg run graphs/tello_assisted.yaml
#      The tello node sends `command` until the drone answers ok (status "connected").
#   3. Keys: t take-off, w/s forward/back, a/d left/right, r/f up/down, q/e yaw, space hover,
#      l land, x EMERGENCY (motors off), c reset. Keys act while held (auto-repeat); releasing
#      a key stops that motion after teleop.key_timeout_s. Alerts ring the terminal bell.
#   4. A joystick instead: --set teleop.device=joystick (teleop.joystick_path=/dev/input/js0).
#   5. Ctrl-C (or --duration) ends the run: the tello node sends rc 0 0 0 0 and land
#      (tello.land_on_stop). Without commands the drone hovers (tello.cmd_timeout_s).
# Speeds are small on purpose (teleop max 0.5 m/s); tello.max_speed_xy is the speed the Tello's
# stick value 100 gives (calibrate it: it sets how commands map to rc).
graph: tello_assisted
description: operator -> assisted controller -> Tello over SDK 2.0; video pending (map stays empty)
clock: wall
on_error: drop
nodes:
  teleop:
    type: teleop
    params: {device: keyboard, rate_hz: 20, max_speed_xy: 0.5, max_speed_z: 0.4, max_yaw_rate_deg: 45}
    inputs:
      state: controller/state
      drone_status: tello/status   # link lost, battery low: shown and rung like the controller's alerts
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
      cmd: controller/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: tello/imu, queue: 64}}
  # --- vision chain, idle until tello/image publishes (video pending) ---
  gate:
    type: key_image_gate
    inputs:
      image: {from: tello/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}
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
  # --- map and its query, as in graphs/collision_avoidance.yaml ---
  map:
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    type: controller
    # video pending: max_empty_s off (the map cannot fill without images); set it back to 5
    # once tello/image publishes. Baseline motion off: it only serves triangulation.
    params: {mode: assisted, hr_max: 0.1, d_crit: 2.0, max_empty_s: 1000000, assisted_baseline: false}
    inputs:
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      operator_cmd: {from: teleop/cmd, queue: 4, policy: drop_oldest}
      reset: teleop/reset
    clients: {map: query/collision_check}
