# Soak test (issue 8, docs/reliability.md "Soak"): the main job's pipeline
# (graphs/collision_avoidance.yaml, same nodes, queues and latencies) for a 30-minute simulated
# flight down the 1 km track of graphs/scenes/soak_track.yaml, on the deterministic clock
# (faster than real time). Added: resource_monitor (resident memory, descriptors, threads of the
# process every 10 s of flight) and the flight log's map and check rows (map size and age, the
# map age behind every collision check). tools/soak/soak.py runs it, checks it and plots it:
#
#   python3 tools/soak/soak.py                 # 30 min of flight
#   dfg run graphs/soak.yaml --set source.duration=120 --set monitor.file=r.csv --set log.file=f.csv
graph: soak
description: the main pipeline for 30 minutes down a 1 km track past printed posts (soak test)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 1800, scene: scenes/soak_track.yaml,
             turbulence_velocity: 0.0, turbulence_yaw_rate: 0.0}
    inputs:
      cmd: controller/cmd
  pose:
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}}
  gate:
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4, policy: drop_oldest}
      pose: {from: pose/pose, queue: 256}
    params: {min_baseline: 0.2}
    latency: 0.002
  sift:
    type: sift
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_features: 1000}
    latency: 0.045
  matcher:
    type: matcher
    inputs: {features: sift/features}
    latency: 0.003
  five_point:
    type: five_point
    inputs: {matches: matcher/matches}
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
      reset: controller/map_reset
    latency: 0.020
  query:
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
    inputs:
      # no pose for 0.2 s (IMU at 170 Hz): the controller hovers (Context::input_late)
      pose: {from: pose/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: query/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pose/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
      map: map/map
      check: controller/check
    params: {file: ""}
  monitor:
    type: resource_monitor
    params: {period_s: 10.0, file: ""}
