# Improvement "imu" of the evaluation (docs/evaluation.md, "Beyond the thesis"):
# graphs/eval_response.yaml with other parameters for the pipeline (the `params:` of its include):
# five_point's refinement: none. The key images' relative pose is the IMU's (pose_integrator),
# not the five-point estimate: between key images B_min apart with the obstacle metres away, the
# five-point pose was measured 2.6-3.2 deg (rotation) and 13-130 deg (baseline direction) off on
# the simulator, the IMU's 0.1-0.5 deg and 0.2-3 deg, and the points triangulated with the
# five-point pose were 0.8 m off the pylon (median) against 0.1 m.
#
#   dfg run graphs/eval_response_imu.yaml --set pipeline.gate.min_baseline=0.1 --set source.seed=3 --set log.file=r.csv
graph: eval_response_imu
description: table 6.2 parameters, emerging obstacle (thesis 6.4.2), checks every 50 ms (IMU relative pose, no five-point refinement)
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
    # the one change against graphs/eval_response.yaml
    params: {refinement: none}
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
