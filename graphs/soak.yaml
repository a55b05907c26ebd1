# Soak test (docs/reliability.md "Soak"): the thesis pipeline (graphs/thesis_altitude.yaml, the
# main job until the depth filter replaced its two-view chain: the same pipeline, queues, latencies and controller) for a 30-minute simulated flight down the
# 1 km track of graphs/scenes/soak_track.yaml, on the deterministic clock (faster than real time).
# Added: resource_monitor (resident memory, descriptors, threads of the process every 10 s of
# flight) and the flight log's map and check rows (map size and age, the map age behind every
# collision check). tools/soak/soak.py runs it, checks it and plots it:
#
#   python3 tools/soak/soak.py                 # 30 min of flight
#   dfg run graphs/soak.yaml --set source.duration=120 --set monitor.file=r.csv --set log.file=f.csv
graph: soak
description: the thesis pipeline for 30 minutes down a 1 km track past printed posts (soak test)
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 1800, scene: scenes/soak_track.yaml,
             turbulence_velocity: 0.0, turbulence_yaw_rate: 0.0}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/collision_avoidance.yaml
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}  # the altimeter, fused into the pose
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
    inputs:
      # no pose for 0.2 s (IMU at 170 Hz): the controller hovers (Context::input_late)
      pose: {from: pipeline/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: pipeline/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pipeline/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
      map: pipeline/map
      check: controller/check
    params: {file: ""}
  monitor:
    type: resource_monitor
    params: {period_s: 10.0, file: ""}
