# Improvement "anchored" of the evaluation (issue 7, docs/evaluation.md, "Beyond the thesis"):
# graphs/eval_response.yaml with one change, five_point's refinement: imu_anchored. The five-point
# step starts from the IMU relative pose and keeps it as a soft constraint (rotation sigma
# 0.5 deg, direction 5 deg, pixel sigma 0.5 px): the matches correct what they determine and
# the prior holds what they do not (between key images B_min apart with the obstacle metres
# away the unconstrained five-point pose was 2.6-3.2 deg and 13-130 deg off, the IMU's 0.1-0.5
# and 0.2-3 deg).
#
# Experiment 3 of the evaluation (thesis 6.4.2, table 6.3): response time to an emerging obstacle.
# Table 6.2's parameters (graphs/thesis.yaml) on the scene graphs/scenes/emerging_obstacle.yaml:
# the simulator flies the drone up and down at 0.5 m/s by itself (direct operator; the
# controller's commands are ignored), and at t0 = 8 s a box appears with its face 1.75 m ahead.
# The thesis ran a collision check after every map insertion instead of a controller; here the
# autonomous controller with its baseline motion off and an 100 m forward step (200 s) re-queries the
# forward direction every control tick (check_during_motion), and logs a state with the hit
# rate whenever a check says unsafe. t1 = first such state after t0 (tools/eval/response_time.py).
# The fail-safes on an old or empty map are switched off: they would hover the (ignored) drone
# and stop the checks; they are not part of the thesis' experiment.
#
# dfg run graphs/eval_response_anchored.yaml --set gate.min_baseline=0.1 --set source.seed=3 --set log.file=r.csv
graph: eval_response_anchored
description: table 6.2 parameters, emerging obstacle (thesis 6.4.2), checks every 50 ms (five-point refinement anchored to the IMU prior)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/emerging_obstacle.yaml}
    inputs:
      cmd: controller/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}}
  gate:
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}   # B_min
    latency: 0.002
  sift:
    type: sift
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_features: 1000}
    latency: 0.045
  matcher:
    type: matcher
    inputs: {features: sift/features}
    latency: 0.003
  five_point:
    type: five_point
    inputs: {matches: matcher/matches}
    params: {refinement: imu_anchored}   # the one change against graphs/eval_response.yaml
    latency: 0.006
  triangulator:
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
    latency: 0.001
  bpa:
    type: bpa
    inputs: {cloud: triangulator/cloud}
    params: {rho: 0.3}
    latency: 0.010
  map:
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5]}
    latency: 0.020
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    type: controller
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0, forward_distance: 100, check_during_motion: true,
             control_period_s: 0.05, max_map_age_s: 1000000, max_empty_s: 1000000}
    inputs:
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
    clients: {map: query/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pose/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
    params: {file: ""}
