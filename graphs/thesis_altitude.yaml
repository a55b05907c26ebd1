# The main job until the depth filter replaced the two-view chain there: the thesis' pipeline
# (graphs/pipeline/collision_avoidance.yaml, table 6.2's parameters) with the simulated
# altimeter's height (drone_source `height`, like the AR.Drone's ultrasonic sensor) fused into the
# pose (pose_integrator's optional `height` input): improvement "altitude" of docs/evaluation.md.
# The thesis' navdata velocities carry a bias that makes the altitude drift by tens of centimetres
# a minute; the altimeter bounds it. Against graphs/thesis.yaml it took the autonomous flights from
# 2/6 past the pylons with 3 collisions to 4/6 with none.
#
# The simulated AR.Drone (10 fps camera at 640x360, 170 Hz navdata, a 25 Hz ultrasonic altimeter)
# starts 2 m in front of two textured pylons (thesis 6.5): IMU poses select key images; SIFT
# features of consecutive key images are matched, the relative pose refined by the five-point
# algorithm, points triangulated, densified by ball pivoting and inserted into an OctoMap.
#
#   dfg run graphs/thesis_altitude.yaml
#   dfg run graphs/thesis_altitude.yaml --set pipeline.gate.min_baseline=0.3 --trace trace.json
graph: thesis_altitude
description: table 6.2 parameters, autonomous forward flight past two pylons, simulated (altimeter fused into the pose)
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
    include: pipeline/collision_avoidance.yaml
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
