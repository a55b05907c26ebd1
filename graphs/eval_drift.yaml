# Drift of the pose estimate (table 6.1's form; tools/eval/drift.py): the simulator flies a
# scene's own operator script (graphs/scenes/sway_track.yaml, or boxes_track.yaml over crates
# and tables) for 60 s without a camera, and two pose integrators run side by side on the same
# navdata: `imu` as the thesis (IMU only), `imu_altitude` with the altimeter's height fused.
#
#   dfg run graphs/eval_drift.yaml --record d.mcap --edges source/ground_truth,imu/pose,imu_altitude/pose
graph: eval_drift
description: IMU-only and IMU + altitude pose integration side by side on a 60 s simulated flight
clock: deterministic
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 0, duration: 60, scene: scenes/sway_track.yaml}
  imu:
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}}
  imu_altitude:
    type: pose_integrator
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}
