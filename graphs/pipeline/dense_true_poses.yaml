# A diagnostic, not a pipeline to fly (a drone has no true poses): the main pipeline's depth
# filter, map and query server (graphs/pipeline/dense_vision.yaml, same parameters and modelled
# latencies) on the simulator's true camera poses instead of the camera-corrected IMU pose.
# Experiment 7 flies it beside the main pipeline (tools/eval/map_quality.py --variants
# true_poses) to split the map's phantom cells into those the depth filter makes and those the
# pose's drift adds (the map is scored in the estimated frame). Keep it in step with
# dense_vision.yaml.
graph: dense_true_poses_pipeline
description: the main pipeline's depth filter and map on the simulator's true poses (diagnostic)
params:
  ambiguity_margin: 0.03
  min_update_spacing: 0.0
  reference_max_frames: 10
  fill_frames: 2
inputs:
  truth: [gate/pose, map/pose, query/pose]
  image: gate/image
  map_reset: map/reset
outputs:
  map: map/map
  collision_check: query/collision_check
nodes:
  gate:
    type: key_image_gate
    params: {min_baseline: 0.0001}
    latency: 0.004
  depth:
    type: depth_filter
    inputs:
      frame: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {min_observations: 5, min_inlier_probability: 0.6, drop_inlier_probability: 0.4,
             ambiguity_margin: "${ambiguity_margin}", min_update_spacing: "${min_update_spacing}",
             reference_max_frames: "${reference_max_frames}", fill_frames: "${fill_frames}",
             fill_shed_after_s: 0.1}
    latency: 0.05
  map:
    type: map
    inputs:
      cloud: depth/cloud
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5], l_min: -0.8}
    latency: 0.005
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
