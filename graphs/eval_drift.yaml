# Drift of the pose estimate (table 6.1's form; tools/eval/drift.py): the simulator flies a
# scene's own operator script (graphs/scenes/sway_track.yaml, or boxes_track.yaml over crates
# and tables) for 60 s, and three estimates run side by side on the same navdata: `imu` as the
# thesis (IMU only), `imu_altitude` with the altimeter's height fused, and `vision`: that pose
# corrected by the camera (visual_correction: tracked landmarks, PnP, a Kalman filter of the
# drift), fed every frame with its IMU + altitude pose by `frames`.
#
#   dfg run graphs/eval_drift.yaml --record d.mcap --edges source/ground_truth,imu/pose,imu_altitude/pose,vision/pose
graph: eval_drift
description: IMU-only, IMU + altitude and IMU + altitude + vision poses side by side on a 60 s simulated flight
clock: deterministic
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, duration: 60, scene: scenes/sway_track.yaml}
  imu:
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 64}}
  imu_altitude:
    type: pose_integrator
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}
  frames:
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 4}
      pose: {from: imu_altitude/pose, queue: 256}
    params: {min_baseline: 0.0001}  # every frame that moved, with its pose
  vision:
    type: visual_correction
    inputs:
      imu_pose: {from: imu_altitude/pose, queue: 256}
      imu_frame: {from: frames/key_image, queue: 4}
