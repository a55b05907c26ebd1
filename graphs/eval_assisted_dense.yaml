# Variant "dense" of experiment 5 (assisted flights): graphs/eval_assisted.yaml with the
# depth-filter pipeline (graphs/pipeline/dense.yaml: every frame with its IMU pose into
# nodes/depth_filter) in place of table 6.2's two-view chain; the controller, the operator and
# the scenes are the same. Its thresholds were set on the main job's pylons (docs/dense.md);
# the four obstacles here were not used to set them.
#
#   dfg run graphs/eval_assisted_dense.yaml --set source.scene=scenes/assisted_wiry_frame.yaml --set source.seed=2
graph: eval_assisted_dense
description: depth-filter pipeline, assisted flight towards one obstacle (thesis 6.6)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/assisted_textured_pylon.yaml}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense.yaml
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
