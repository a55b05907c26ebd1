# The thesis' monocular collision-avoidance pipeline, as a subgraph: every simulated graph
# (graphs/collision_avoidance.yaml, thesis*.yaml, eval_*.yaml, soak.yaml) includes it with the
# id `pipeline`, so that its nodes are named pipeline.pose, pipeline.gate, ..., and adds a
# source, a controller and a flight log of its own.
#
# IMU poses (pose_integrator) select key images (key_image_gate, baseline B_min); features of
# consecutive key images are matched (the `matching` stage, pipeline.matching.*), the relative
# pose refined by the five-point algorithm, points triangulated, densified by ball pivoting and
# inserted into an OctoMap (map); query_server answers the controller's collision checks on a
# copy of the latest map. Parameters are table 6.2's (thesis 6.1): B_min 0.2 m, BPA radius rho
# 0.3 m, OctoMap resolution 0.1 m, maximum ray length 5 m, volume of interest 5x5x5 m.
#
# Deterministic clock: each vision/map node's outputs are delayed by a fixed cost (`latency`,
# seconds) close to what it measures on one core of a 2-core EPYC VM (node READMEs), so that
# response times stay honest. On the wall clock `latency` is ignored.
#
# The including graph wires (as graphs/collision_avoidance.yaml does):
#   imu: {from: source/imu, queue: 64}
#   image: {from: source/image, queue: 4, policy: drop_oldest}
#   map_reset: controller/map_reset
# and takes pipeline/pose (camera poses in W), pipeline/map (the OctoMap) and the service
# pipeline/collision_check (clients: {map: pipeline/collision_check}).
graph: collision_avoidance_pipeline
description: IMU poses, key images, matching, five-point, points, BPA, OctoMap, collision checks
params:
  # The stage between key images and the five-point step, a subgraph file next to this one:
  # sift_matching.yaml (SIFT + ratio matching, the thesis') or flow_matching.yaml (optical-flow
  # tracks); it takes key images (input key_image) and gives matches (output matches).
  matching: sift_matching.yaml
  # five_point's refinement: five_point (the thesis'), none (the IMU relative pose) or
  # imu_anchored (five-point started from the IMU prior and held to it); nodes/five_point/README.md
  refinement: five_point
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
  gate:
    type: key_image_gate
    inputs:
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}   # B_min
    latency: 0.002
  matching:
    include: "${matching}"
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
  five_point:
    type: five_point
    inputs: {matches: matching/matches}
    params: {refinement: "${refinement}"}
    latency: 0.006
  triangulator:
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
    latency: 0.001
  bpa:
    type: bpa
    inputs: {cloud: triangulator/cloud}
    params: {rho: 0.3}
    latency: 0.010
  map:
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5]}
    latency: 0.020
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
