# Experiment 7 of the evaluation (map quality): graphs/eval_assisted.yaml (the table 6.2
# pipeline, assisted flight towards one obstacle) with the simulator's true depth images and a
# map_quality node, which maps them at the true poses with the same OctoMap resolution and
# range and scores every map inside its volume of interest: the share of the truly occupied
# cells the map marks occupied, and the share of the map's occupied cells that are truly free
# (the ground, W y = +1.0 m, left out of both). tools/eval/map_quality.py runs it per obstacle,
# seed and variant (--set five_point.refinement=none | imu_anchored).
#
#   dfg run graphs/eval_map_quality.yaml --set quality.file=q.csv
graph: eval_map_quality
description: assisted flight (table 6.2 pipeline) with every map scored against the true depth (map quality)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/assisted_textured_pylon.yaml,
             publish_depth: true}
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
  quality:
    type: map_quality
    inputs:
      map: {from: map/map, queue: 16}
      depth: {from: source/depth, queue: 8}
      truth: {from: source/ground_truth, queue: 256}
    params: {file: "", ground_y: 1.0, score_every: 1}
