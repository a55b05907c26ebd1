# The thesis' configuration (table 6.2), reproduced faithfully for the evaluation: IMU-based
# localization, B_min 0.2 m (0.1 / 0.3 via --set pipeline.gate.min_baseline=...), OctoMap
# resolution 0.1 m, BPA radius rho 0.3 m, maximum ray length 5 m, volume of interest 5x5x5 m
# (graphs/pipeline/collision_avoidance.yaml), collision-check rectangle 1.0 x 0.5 m, d_crit 2 m,
# HR_max 0.1. Otherwise as graphs/collision_avoidance.yaml (autonomous flight past two pylons,
# deterministic clock with fixed per-node latencies), with a 40 s flight and no pose deadline on
# the controller. Every evaluation table has a row/column for this graph.
#
#   dfg run graphs/thesis.yaml
#   dfg run graphs/thesis.yaml --clock wall --workers 1 --trace trace.json
graph: thesis
description: table 6.2 parameters, autonomous forward flight past two pylons, simulated
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    # altitude_hold_tau: the AR.Drone holds its altitude on its ultrasonic sensors (thesis 3.2);
    # without it the simulated gusts add up to tens of centimetres of altitude drift in a
    # flight of a minute of baseline motions (it put the drone on the floor)
    params: {backend: sim, seed: 1, fps: 10, duration: 40, altitude_hold_tau: 1.0}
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
