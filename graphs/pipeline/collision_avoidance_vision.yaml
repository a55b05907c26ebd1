# pipeline/collision_avoidance.yaml (the thesis' chain) with the IMU pose corrected by the
# camera (nodes/visual_correction): every frame with its IMU pose (`frames`, a gate with a tenth
# of a millimetre of B_min) goes through visual_correction, whose corrected pose selects the key
# images (`gate`, B_min as in the thesis), places the map's rays and answers the checks. Same
# exported ports as pipeline/collision_avoidance.yaml. visual_correction has no modelled
# latency (see pipeline/dense_vision.yaml for why).
graph: collision_avoidance_vision_pipeline
description: IMU poses corrected by tracked landmarks, key images, matching, five-point, points, BPA, OctoMap, collision checks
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
  image: [frames/image, gate/image]
  map_reset: map/reset
outputs:
  pose: vision/pose
  map: map/map
  collision_check: query/collision_check
nodes:
  pose:
    type: pose_integrator
  frames:
    type: key_image_gate
    inputs:
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.0001}  # every frame that moved, with its IMU pose
    latency: 0.004
  vision:
    type: visual_correction
    inputs:
      imu_pose: {from: pose/pose, queue: 256}
      imu_frame: {from: frames/key_image, queue: 2, policy: drop_oldest}
  gate:
    type: key_image_gate
    inputs:
      pose: {from: vision/pose, queue: 256}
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
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5]}
    latency: 0.020
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
