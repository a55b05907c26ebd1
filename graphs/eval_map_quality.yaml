# Experiment 7 of the evaluation (map quality): graphs/eval_assisted.yaml (the table 6.2
# pipeline, assisted flight towards one obstacle) with the simulator's true depth images and a
# map_quality node, which maps them at the true poses with the same OctoMap resolution and
# range and scores every map inside its volume of interest: the share of the truly occupied
# cells the map marks occupied, and the share of the map's occupied cells that are truly free
# (the ground, W y = +1.0 m, left out of both). tools/eval/map_quality.py runs it per obstacle,
# seed and variant (--set pipeline.five_point.refinement=none | imu_anchored).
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
  pipeline:
    include: pipeline/collision_avoidance.yaml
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
  quality:
    type: map_quality
    inputs:
      map: {from: pipeline/map, queue: 16}
      depth: {from: source/depth, queue: 8}
      truth: {from: source/ground_truth, queue: 256}
      # for frame: drone (the map as it stands around the drone); the default, world, ignores it
      estimate: {from: pipeline/pose, queue: 256}
    params: {file: "", ground_y: 1.0, score_every: 1}
