# Variant "dense + vision" of experiment 3 (response time to an emerging obstacle), the main graph's
# pipeline: graphs/eval_response_dense.yaml with the IMU pose corrected by the camera in front of
# the depth filter (graphs/pipeline/dense_vision.yaml). Its gate passes every frame that moved
# (B_min 0.1 mm): run the tool with --bmin 0.0001.
#
#   python3 tools/eval/response_time.py --graph graphs/eval_response_dense_vision.yaml --bmin 0.0001 --tag _dense_vision
graph: eval_response_dense_vision
description: depth filter with the visual drift correction, emerging obstacle (thesis 6.4.2), checks every 50 ms
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/emerging_obstacle.yaml}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense_vision.yaml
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
