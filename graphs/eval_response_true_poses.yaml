# Experiment 3 (response time), a diagnostic: graphs/eval_response_dense_vision.yaml with the
# depth filter, the map and the controller on the simulator's true poses
# (graphs/pipeline/dense_true_poses.yaml): how fast the main pipeline's depth filter finds the
# emerging obstacle when the pose has no error at all.
#
#   python3 tools/eval/response_time.py --graph graphs/eval_response_true_poses.yaml --bmin 0.0001
graph: eval_response_true_poses
description: the main pipeline's depth filter and map on true poses (diagnostic), emerging obstacle (thesis 6.4.2), checks every 50 ms
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/emerging_obstacle.yaml}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense_true_poses.yaml
    inputs:
      truth: {from: source/ground_truth, queue: 256}
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, rect_width: 1.0, rect_height: 0.5,
             baseline_amplitude: 0, forward_distance: 100, check_during_motion: true,
             control_period_s: 0.05, max_map_age_s: 1000000, max_empty_s: 1000000}
    inputs:
      pose: {from: source/ground_truth, queue: 4, policy: drop_oldest}
    clients: {map: pipeline/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: source/ground_truth
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
    params: {file: ""}
