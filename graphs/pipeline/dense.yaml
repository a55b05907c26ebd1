# The collision-avoidance pipeline with the multi-frame depth filter (nodes/depth_filter) in
# place of the thesis' two-view chain (SIFT, matching, five-point, triangulation, BPA): as a
# subgraph with the same exported ports as pipeline/collision_avoidance.yaml, so that a graph
# can include either one with the id `pipeline`.
#
# IMU poses (pose_integrator) are paired with every camera frame by a key_image_gate whose
# B_min is a tenth of a millimetre (so every frame that moved at all passes, undistorted, with
# its interpolated pose); depth_filter picks its own reference frames among them, updates its
# seeds with each frame and sends converged points to the OctoMap (map), whose collision checks
# query_server answers. Map parameters are the thesis' (table 6.2).
#
# Deterministic clock: `latency` is each node's fixed cost in simulated time; depth_filter's
# 0.05 s is above its mean cost per frame in this flight on the 2-core VM (31-37 ms, p90
# 59-71 ms; its benchmark: 12 ms per frame 2 m and 23 ms 1 m before the pylons; docs/dense.md).
graph: dense_pipeline
description: IMU poses, every frame with its pose, depth filter, OctoMap, collision checks
inputs:
  imu: pose/imu
  height: pose/height
  image: gate/image
  map_reset: map/reset
outputs:
  pose: pose/pose
  map: map/map
  collision_check: query/collision_check
nodes:
  pose:
    type: pose_integrator
  # `gate`, as in the thesis pipeline, so that a tool's pipeline.gate.min_baseline reaches it
  gate:
    type: key_image_gate
    inputs:
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.0001}
    latency: 0.004
  depth:
    type: depth_filter
    inputs:
      frame: {from: gate/key_image, queue: 2, policy: drop_oldest}
    # Publication thresholds looser than the node's defaults (those are 10 observations, inlier
    # probability 0.7, ambiguity margin 0.1): with the defaults the flights on IMU poses
    # got 2529 and 436 points in 60 s (seeds 1 and 2), the map went stale (hover fail-safe) and
    # the second flight hit a pylon; with these, 22004 and 19493 points and no collision. On
    # true poses these thresholds keep the median error at 0.13 % but put 1.2 % of the wiry
    # frame's points more than 0.5 m before every surface (nodes/depth_filter/README.md).
    params: {min_observations: 5, min_inlier_probability: 0.6, ambiguity_margin: 0.03}
    latency: 0.05
  map:
    type: map
    inputs:
      cloud: depth/cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5]}
    # its measured cost per cloud, as in graphs/pipeline/dense_vision.yaml (p99 1.5 ms, and the
    # query server's update 2.1 ms; 50 ms before, the thesis chain's mesh insertion)
    latency: 0.005
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
