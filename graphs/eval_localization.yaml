# Experiment 6 of the evaluation (thesis 6.2, 6.3; table 6.1, figure 6.5): the table 6.2 pipeline
# (graphs/thesis.yaml, the same nodes, parameters and latencies) on graphs/scenes/sway_track.yaml,
# where the simulator flies a forward track with sideways sway and bobbing by itself (the
# controller's commands are ignored), for 40 s. tools/eval/localization.py runs it for B_min 0.1
# to 1.0 m, records the relative poses of the five-point step and the ground truth, and compares
# the IMU and the five-point relative motion between key images with the truth.
#
#   dfg run graphs/eval_localization.yaml --set pipeline.gate.min_baseline=0.5 --record r.mcap --compression none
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
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0.4}
    inputs:
      pose: {from: pipeline/pose, queue: 4, policy: drop_oldest}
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
