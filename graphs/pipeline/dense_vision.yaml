# pipeline/dense.yaml with the IMU pose corrected by the camera (nodes/visual_correction):
# every frame with its IMU pose goes through visual_correction (tracked landmarks, PnP, a Kalman
# filter of the drift) before the depth filter, and the map, the collision checks and the
# exported pose use the corrected pose. Same exported ports as pipeline/dense.yaml.
#
# Deterministic clock: visual_correction has no modelled latency. A node's `latency` is charged
# for every callback, and this node's are mostly IMU poses (170 Hz, about a microsecond each):
# 10 ms each overloaded it (4542 of 10800 inputs dropped in a first try). Its cost per frame
# (nodes/visual_correction/README.md, benchmark) is not in the simulated time.
graph: dense_vision_pipeline
description: IMU poses corrected by tracked landmarks, every frame, depth filter, OctoMap, collision checks
params:
  # The depth filter's match ambiguity margin and its update spacing (nodes/depth_filter/README.md,
  # "Repeated views"): the main graph's 0.03 and 0 (every frame) fly look-first fastest;
  # graphs/assisted.yaml sets 0.1 and 0.02 m, fewer phantom points (docs/evaluation.md, 5 and 7).
  ambiguity_margin: 0.03
  min_update_spacing: 0.0
  # The depth filter's newest reference at most this many frames old (nodes/depth_filter/README.md,
  # "References"): 10 here, for the long-lived seeds whose far points tell the look-first
  # controller a corridor is free (2: 2-4 of 6 flights passed in 60 s instead of 6 of 6);
  # graphs/assisted.yaml sets 2, so that what comes into view is seeded within 0.2 s (the
  # emerging obstacle of experiment 3 found in 1.05 s instead of 1.95 s; docs/evaluation.md,
  # "References every other frame").
  reference_max_frames: 10
  # Every other frame a fill reference seeds what no seed of the regular references matched (an
  # obstacle that came into view, what a turn reveals; nodes/depth_filter/README.md, "Fill
  # references"): the emerging obstacle found in 1.25 s instead of 1.65 s, look-first flights
  # past in 15-17 s instead of 19-20 s; it costs the depth filter about 1.6x its time per frame
  # (docs/evaluation.md, "Fill references"). graphs/assisted.yaml keeps it off (0). A frame that
  # reaches the depth filter more than a camera period (0.1 s) after its capture updates and
  # makes no fill (fill_shed_after_s below): on a machine that cannot keep up live, the fills go
  # first; under the deterministic clock no frame is that late (the flights are unchanged).
  fill_frames: 2
inputs:
  imu: pose/imu
  height: pose/height
  image: gate/image
  map_reset: map/reset
outputs:
  pose: vision/pose
  map: map/map
  collision_check: query/collision_check
nodes:
  pose:
    type: pose_integrator
  gate:
    type: key_image_gate
    inputs:
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.0001}
    latency: 0.004
  vision:
    type: visual_correction
    inputs:
      imu_pose: {from: pose/pose, queue: 256}
      imu_frame: {from: gate/key_image, queue: 2, policy: drop_oldest}
    # frame_period_s 0.07: a camera faster than 10 fps is tracked at about 10 Hz, the frames in
    # between pass with the current correction (a 20 fps camera tracked at 20 Hz held the drift
    # worse: nodes/visual_correction/README.md, "Faster cameras"); every frame of a 10 fps camera
    # is tracked (the flights are the same byte for byte)
    params: {frame_period_s: 0.07}
  depth:
    type: depth_filter
    inputs:
      frame: {from: vision/frame, queue: 2, policy: drop_oldest}
    # drop_inlier_probability 0.4 (the node's default 0.2): a seed whose searches keep finding
    # nothing goes after about 6 misses instead of 30; two of three searches had found no match,
    # and the filter's time per frame fell by about 40 % with the same flights
    # (docs/evaluation.md, "Seeds that keep missing")
    params: {min_observations: 5, min_inlier_probability: 0.6, drop_inlier_probability: 0.4,
             ambiguity_margin: "${ambiguity_margin}", min_update_spacing: "${min_update_spacing}",
             reference_max_frames: "${reference_max_frames}", fill_frames: "${fill_frames}",
             fill_shed_after_s: 0.1}
    latency: 0.05
  map:
    type: map
    inputs:
      cloud: depth/cloud
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
    # l_min -0.8 (table 6.2: -1.4): a cell seen free turns occupied after two hits, not four.
    # Each converged point is one hit, so the thesis' bound made the emerging obstacle of
    # experiment 3 wait for four (median 2.35 s; 2.15 s with -0.8); -0.4 (one hit) brought back
    # single phantom points as stops (docs/evaluation.md, "One ray per point").
    params: {resolution: 0.1, max_range: 5.0, voi_size: [5, 5, 5], l_min: -0.8}
    # 5 ms per cloud: measured in the main job's flight (--trace, 2-core VM, 2026-12-25) the
    # map's cloud callback took p99 1.5 ms (max 1.9 ms) and the query server's update from the
    # map p99 2.1 ms (max 3.3 ms; it has no latency of its own). The 50 ms charged before (the
    # thesis chain's mesh insertion) made every cloud miss the controller's next check: the
    # simulated drone decided 197 ms after a capture, the live one 92 ms (docs/evaluation.md,
    # "The map's cost in simulated time")
    latency: 0.005
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: vision/pose, queue: 4, policy: drop_oldest}
