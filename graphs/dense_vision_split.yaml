# The main job split between the drone and a ground station over Cyclone DDS: the pipeline of
# graphs/collision_avoidance.yaml (graphs/pipeline/dense_vision.yaml), with what the drone needs
# to fly on the drone and the depth filter, the map and its query server on the ground.
#
#   drone:  source, pose integrator, every-frame gate, visual correction (3 ms a frame: the
#           corrected pose stays on the drone, where the controller needs it at 170 Hz),
#           controller, flight log
#   ground: depth filter (17 ms a frame), map, query server
#
# Over DDS: every camera frame with its corrected pose (vision/frame, 640x360, 10 per second),
# the corrected poses (vision/pose, for the map and the query server), the controller's map
# resets, and the collision-check service (one call per control tick). The controller's
# fail-safes hold across the link: no reply within query_timeout_s, a stale or empty map, or a
# map that lost its clouds (a restarted ground) hovers the drone (nodes/controller/README.md).
#
#   dfg launch graphs/dense_vision_split.yaml                # both hosts on this machine
#   dfg run graphs/dense_vision_split.yaml --host ground     # on the ground station
#   dfg run graphs/dense_vision_split.yaml --host drone      # on the drone (or its companion)
#   dfg run graphs/dense_vision_split.yaml --clock deterministic   # in one process, as a check
graph: dense_vision_split
description: depth filter with the visual drift correction, split between drone and ground over Cyclone DDS
clock: wall
on_error: drop
hosts:
  drone: {}
  ground: {}
nodes:
  source:
    host: drone
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 60, altitude_hold_tau: 1.0}
    inputs:
      cmd: controller/cmd
  pose:
    host: drone
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}, height: {from: source/height, queue: 16}}
  gate:
    host: drone
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.0001}
    latency: 0.004
  vision:
    host: drone
    type: visual_correction
    inputs:
      imu_pose: {from: pose/pose, queue: 256}
      imu_frame: {from: gate/key_image, queue: 2, policy: drop_oldest}
  depth:
    host: ground
    type: depth_filter
    inputs:
      frame: {from: vision/frame, queue: 2, policy: drop_oldest}
    # as in graphs/pipeline/dense_vision.yaml, the fill references included
    params: {min_observations: 5, min_inlier_probability: 0.6, drop_inlier_probability: 0.4,
             ambiguity_margin: 0.03, fill_frames: 2}
    latency: 0.05
  map:
    host: ground
    type: map
    inputs:
      cloud: depth/cloud
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
    # l_min as in graphs/pipeline/dense_vision.yaml (a cell seen free turns occupied after two
    # depth-filter points)
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5], l_min: -0.8}
    # as in graphs/pipeline/dense_vision.yaml (its measured cost per cloud)
    latency: 0.005
  query:
    host: ground
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
  controller:
    host: drone
    type: controller
    # as in graphs/collision_avoidance.yaml
    params:
      mode: look_first
      d_crit: 2.0
      baseline_amplitude: 0.4
      check: corridor
      clearance_margin: 0.35
      corridor_min_cells: 3
      unknown_rate_max: 0.5
    inputs:
      pose: {from: vision/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: query/collision_check}
  log:
    host: drone
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: vision/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
