# Improvement "imu" of the evaluation (issue 7, docs/evaluation.md, "Beyond the thesis"):
# graphs/thesis.yaml with one change, five_point's refinement: none. The key images' relative
# pose is the IMU's (pose_integrator), not the five-point estimate, which was measured
# 2.6-3.2 deg (rotation) and 13-130 deg (baseline direction) off on the simulator where the
# IMU's was 0.1-0.5 deg and 0.2-3 deg off (graphs/eval_assisted_imu.yaml has the figures).
#
# The thesis' configuration (table 6.2), reproduced faithfully for the evaluation (issue 7):
# IMU-based localization, B_min 0.2 m (0.1 / 0.3 via --set gate.min_baseline=...), OctoMap
# resolution 0.1 m, BPA radius rho 0.3 m, maximum ray length 5 m, volume of interest 5x5x5 m,
# collision-check rectangle 1.0 x 0.5 m, d_crit 2 m, HR_max 0.1. Otherwise identical to
# graphs/collision_avoidance.yaml (autonomous flight past two pylons, deterministic clock with
# fixed per-node latencies). Every evaluation table has a row/column for this graph.
#
# dfg run graphs/thesis_imu.yaml
# dfg run graphs/thesis_imu.yaml --clock wall --workers 1 --trace trace.json
graph: thesis_imu
description: table 6.2 parameters, autonomous forward flight past two pylons, simulated (IMU relative pose, no five-point refinement)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    # altitude_hold_tau: the AR.Drone holds its altitude on its ultrasonic sensors (thesis 3.2);
    # without it the simulated gusts add up to tens of centimetres of altitude drift in a
    # flight of a minute of baseline motions (it put the drone on the floor)
    params: {backend: sim, seed: 1, fps: 10, duration: 40, altitude_hold_tau: 1.0}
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
    params: {refinement: none}   # the one change against graphs/thesis.yaml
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
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.4}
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
