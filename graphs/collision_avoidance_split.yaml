# The thesis pipeline split across two machines: the drone and a ground station.
#
# On the drone: the camera/IMU source, the pose integrator, the key-image gate and the
# controller. Only key images (about 1 per second, not the 10 fps stream), poses and the map
# reset cross the link; the map, the vision chain and the query server run on the ground.
# The controller stays on the drone so that a lost link fails towards stopping there: its map
# queries cross the link with a 50 ms timeout, and a missing reply makes it hover.
#
#   dfg launch graphs/collision_avoidance_split.yaml          # both hosts on this machine
#   dfg run graphs/collision_avoidance_split.yaml --host drone   # on the drone
#   dfg run graphs/collision_avoidance_split.yaml --host ground  # on the ground station
#
# The file says wall clock (a real drone); `--clock deterministic` runs both hosts under one
# simulated clock (framework/dds/src/step_clock.hpp) and gives the in-process results exactly:
#   dfg launch graphs/collision_avoidance_split.yaml --clock deterministic --record split
graph: collision_avoidance_split
description: thesis pipeline split between drone and ground over Cyclone DDS
clock: wall
on_error: drop
hosts:
  drone: {}
  ground: {}
nodes:
  source:
    host: drone
    type: drone_source
    # altitude_hold_tau: the AR.Drone holds its altitude on its ultrasonic sensors (thesis 3.2);
    # without it the simulated gusts add up to tens of centimetres of altitude drift in a
    # flight of a minute of baseline motions (it put the drone on the floor)
    params: {backend: sim, seed: 1, fps: 10, duration: 40, altitude_hold_tau: 1.0}
    inputs:
      cmd: controller/cmd
  pose:
    host: drone
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}, height: {from: source/height, queue: 16}}
  gate:
    host: drone
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}
  sift:
    host: ground
    type: sift
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_features: 1000}
  matcher:
    host: ground
    type: matcher
    inputs: {features: sift/features}
  five_point:
    host: ground
    type: five_point
    inputs: {matches: matcher/matches}
  triangulator:
    host: ground
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
  bpa:
    host: ground
    type: bpa
    inputs: {cloud: triangulator/cloud}
    params: {rho: 0.3}
  map:
    host: ground
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
  query:
    host: ground
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    host: drone
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
    inputs:
      # no pose for 0.2 s (IMU at 170 Hz): the controller hovers (Context::input_late)
      pose: {from: pose/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: query/collision_check}
  log:
    host: drone
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pose/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
