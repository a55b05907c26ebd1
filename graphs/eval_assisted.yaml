# Experiment 5 of the evaluation (thesis 6.6, table 6.4): assisted flights. Table 6.2's pipeline
# (graphs/thesis.yaml) with the controller in assisted mode: the scene's scripted operator flies
# 0.5 m/s towards the obstacle from 5 m; every operator command is checked by a map query in its
# direction of motion, with the automatic baseline motion added; HR_max 0.15 (the thesis'
# outdoor value), d_crit 2 m, B_min 0.2 m. Choose the obstacle with source.scene:
#
#   dfg run graphs/eval_assisted.yaml --set source.scene=scenes/assisted_weak_pylon.yaml --set source.seed=2
graph: eval_assisted
description: table 6.2 parameters, assisted flight towards one obstacle (thesis 6.6)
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
