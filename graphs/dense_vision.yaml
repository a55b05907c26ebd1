# graphs/dense.yaml with the IMU pose corrected by the camera (graphs/pipeline/dense_vision.yaml:
# nodes/visual_correction between the every-frame gate and the depth filter; the map, the checks,
# the controller and the flight log use the corrected pose). Measured in experiment 4 of
# docs/evaluation.md beside dense.
#
#   dfg run graphs/dense_vision.yaml
graph: dense_vision
description: depth-filter pipeline with the visual drift correction, autonomous forward flight past two pylons, simulated
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    # altitude_hold_tau: the AR.Drone holds its altitude on its ultrasonic sensors (thesis 3.2);
    # without it the simulated gusts add up to tens of centimetres of altitude drift in a
    # flight of a minute of baseline motions (it put the drone on the floor)
    # 60 s: about 14 decisions of the controller (baseline motion, then a step), enough to pass
    # the pylons (docs/evaluation.md, experiment 4)
    params: {backend: sim, seed: 1, fps: 10, duration: 60, altitude_hold_tau: 1.0}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense_vision.yaml
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}  # the altimeter, fused into the pose
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
    inputs:
      # no pose for 0.2 s (IMU at 170 Hz): the controller hovers (Context::input_late)
      pose: {from: pipeline/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: pipeline/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pipeline/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
