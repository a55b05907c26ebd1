# Experiment 3 of the evaluation (thesis 6.4.2, table 6.3): response time to an emerging obstacle.
# Table 6.2's parameters (graphs/thesis.yaml) on the scene graphs/scenes/emerging_obstacle.yaml:
# the simulator flies the drone up and down at 0.5 m/s by itself (direct operator; the
# controller's commands are ignored), and at t0 = 8 s a box appears with its face 1.75 m ahead.
# The thesis ran a collision check after every map insertion instead of a controller; here the
# autonomous controller with its baseline motion off and an 100 m forward step (200 s) re-queries the
# forward direction every control tick (check_during_motion), and logs a state with the hit
# rate whenever a check says unsafe. t1 = first such state after t0 (tools/eval/response_time.py).
# The fail-safes on an old or empty map are switched off: they would hover the (ignored) drone
# and stop the checks; they are not part of the thesis' experiment.
#
#   dfg run graphs/eval_response.yaml --set pipeline.gate.min_baseline=0.1 --set source.seed=3 --set log.file=r.csv
graph: eval_response
description: table 6.2 parameters, emerging obstacle (thesis 6.4.2), checks every 50 ms
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/emerging_obstacle.yaml}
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
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0, forward_distance: 100, check_during_motion: true,
             control_period_s: 0.05, max_map_age_s: 1000000, max_empty_s: 1000000}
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
