# Improvement "imu" of the evaluation (docs/evaluation.md, "Beyond the thesis"):
# graphs/thesis.yaml with other parameters for the pipeline (the `params:` of its include):
# five_point's refinement: none. The key images' relative pose is the IMU's (pose_integrator),
# not the five-point estimate: between key images B_min apart with the obstacle metres away, the
# five-point pose was measured 2.6-3.2 deg (rotation) and 13-130 deg (baseline direction) off on
# the simulator, the IMU's 0.1-0.5 deg and 0.2-3 deg, and the points triangulated with the
# five-point pose were 0.8 m off the pylon (median) against 0.1 m.
#
#   dfg run graphs/thesis_imu.yaml
#   dfg run graphs/thesis_imu.yaml --clock wall --workers 1 --trace trace.json
graph: thesis_imu
description: table 6.2 parameters, autonomous forward flight past two pylons, simulated (IMU relative pose, no five-point refinement)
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
    # the one change against graphs/thesis.yaml
    params: {refinement: none}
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
