# Improvement "flow" of the evaluation (docs/evaluation.md, "Beyond the thesis"):
# graphs/eval_assisted.yaml with other parameters for the pipeline (the `params:` of its include):
# the matching stage flow_matching.yaml (optical-flow tracks: Shi-Tomasi corners of the previous
# key image tracked into the current one by pyramidal Lucas-Kanade with a forward-backward check)
# in place of SIFT and the ratio matcher, and five_point's refinement: none (the imu variant).
# Why: on the wiry frame and the weakly textured pylon descriptors give too few matches between
# key images 0.2 m apart (0% and 10-80% assisted success); a corner at a beam crossing is
# tracked without one.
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
  pipeline:
    include: pipeline/collision_avoidance.yaml
    # the changes against graphs/eval_assisted.yaml
    params: {matching: flow_matching.yaml, refinement: none}
    inputs:
      imu: {from: source/imu, queue: 64}
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: assisted, hr_max: 0.15, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.4, assisted_baseline: true}
    inputs:
      pose: {from: pipeline/pose, queue: 4, policy: drop_oldest}
      operator_cmd: source/operator_cmd
    clients: {map: pipeline/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pipeline/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
    params: {file: ""}
