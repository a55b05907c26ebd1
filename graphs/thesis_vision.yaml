# graphs/thesis_altitude.yaml (table 6.2's chain, the altimeter fused) with the pose's drift
# corrected by the camera (graphs/pipeline/collision_avoidance_vision.yaml,
# nodes/visual_correction): experiment 4 in docs/evaluation.md, "Beyond the thesis".
#
#   dfg run graphs/thesis_vision.yaml
graph: thesis_vision
description: table 6.2 parameters, autonomous forward flight past two pylons, simulated (altimeter fused, drift corrected by the camera)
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
    include: pipeline/collision_avoidance_vision.yaml
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}  # the one change against graphs/thesis.yaml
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
