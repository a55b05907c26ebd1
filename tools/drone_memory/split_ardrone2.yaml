# The split graph (graphs/collision_avoidance_split.yaml) with an AR.Drone 2.0 node in place of
# the simulator on the drone host: what a real drone's process carries (tools/drone_memory/run.sh
# measures its resident memory against nodes/ar_drone2/tools/fake_ardrone2.py on loopback;
# docs/reliability.md, "Memory of the drone-side process"). No flight log: it needs the
# simulator's truth. The calibration is the run's own (run.sh writes one).
graph: collision_avoidance_split_ardrone2
description: the split graph with an AR.Drone 2.0 node in place of the simulator (drone-side memory)
clock: wall
on_error: drop
hosts:
  drone: {}
  ground: {}
nodes:
  source:
    host: drone
    type: ar_drone2
    params: {drone_ip: 192.168.1.1, calibration: calibration/ardrone2_front.yaml, encoding: gray,
             video_fps: 10}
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
    params: {min_baseline: 0.2}
  sift:
    host: ground
    type: sift
    inputs:
      key_image: {from: gate/key_image, queue: 2, policy: drop_oldest}
    params: {max_features: 1000}
  matcher:
    host: ground
    type: matcher
    inputs: {features: sift/features}
  five_point:
    host: ground
    type: five_point
    inputs: {matches: matcher/matches}
  triangulator:
    host: ground
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
  bpa:
    host: ground
    type: bpa
    inputs: {cloud: triangulator/cloud}
    params: {rho: 0.3}
  map:
    host: ground
    type: map
    inputs:
      cloud: bpa/dense_cloud
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
      reset: controller/map_reset
  query:
    host: ground
    type: query_server
    inputs:
      map: {from: map/map, queue: 1, policy: drop_oldest}
      pose: {from: pose/pose, queue: 4, policy: drop_oldest}
  controller:
    host: drone
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag, enough to exceed B_min = 0.2 m once per half cycle.
    params: {mode: autonomous, hr_max: 0.1, d_crit: 2.0, baseline_amplitude: 0.4}
    inputs:
      # no pose for 0.2 s (IMU at 170 Hz): the controller hovers (Context::input_late)
      pose: {from: pose/pose, queue: 4, policy: drop_oldest, deadline: 0.2}
    clients: {map: query/collision_check}
