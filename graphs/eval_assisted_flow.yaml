# Improvement "flow" of the evaluation (issue 7, docs/evaluation.md, "Beyond the thesis"):
# graphs/eval_assisted_imu.yaml (the IMU relative pose, no five-point refinement) with SIFT and the ratio
# matcher replaced by flow_matcher: Shi-Tomasi corners of the previous key image tracked into the
# current one by pyramidal Lucas-Kanade with a forward-backward check. Why: on the wiry frame and
# the weakly textured pylon descriptors give too few matches between key images 0.2 m apart
# (0% and 10-80% assisted success); a corner at a beam crossing is tracked without one.
#
#   dfg run graphs/eval_assisted_flow.yaml
graph: eval_assisted_flow
description: eval_assisted with the IMU relative pose between key images (no five-point); optical-flow tracks instead of SIFT matching
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/assisted_textured_pylon.yaml}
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
  flow:
    type: flow_matcher   # the second change: optical-flow tracks instead of SIFT + ratio matching
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_corners: 1000}
    latency: 0.060   # measured: p50 59.8 ms (wall clock, 2-core VM, 1000 corners)
  five_point:
    type: five_point
    inputs: {matches: flow/matches}
    params: {refinement: none}   # the first change (as in the imu variant) against graphs/eval_assisted.yaml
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
    params: {mode: assisted, hr_max: 0.15, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.4, assisted_baseline: true}
    inputs:
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      operator_cmd: source/operator_cmd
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
