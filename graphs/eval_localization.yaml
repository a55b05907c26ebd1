# Experiment 6 of the evaluation (thesis 6.2, 6.3; table 6.1, figure 6.5): the table 6.2 pipeline
# (graphs/thesis.yaml, the same nodes, parameters and latencies) on graphs/scenes/sway_track.yaml,
# where the simulator flies a forward track with sideways sway and bobbing by itself (the
# controller's commands are ignored), for 40 s. tools/eval/localization.py runs it for B_min 0.1
# to 1.0 m, records the relative poses of the five-point step and the ground truth, and compares
# the IMU and the five-point relative motion between key images with the truth.
#
#   dfg run graphs/eval_localization.yaml --set gate.min_baseline=0.5 --record r.mcap --compression none
graph: eval_localization
description: table 6.2 pipeline, forward flight with sideways sway (relative motion between key images, thesis 6.3)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 40, scene: scenes/sway_track.yaml}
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
