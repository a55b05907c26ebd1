# The mainset gate.min_baseline=0.3 --trace trace.json
graph: collision_avoidance
description: thesis pipeline, autonomous forward flight past two pylons, simulated
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 40}
    inputs:
      cmd: controller/cmd
  pose:
    type: pose_integratorÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ
    inputs: {imu: {from: source/imu, queue: 64}}
  gate:
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}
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
    latency: 0.020
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    type: controller
    # baseline_amplitude: the commanded +-5.4 m becomes about +-0.2 m of motion through the
    #include:ed drone's velocity blockenough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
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
