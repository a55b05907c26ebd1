# The vision chain on real data: EuRoC MAV frames and IMU in, point clouds out.
#
# drone_source replays the EuRoC excerpt in ../shared/data (cam0 + imu0 + ground truth) under
# the deterministic clock; pose_integrator turns its navdata (derived from the ground-truth
# velocity and attitude, with noise: a derived signal, see nodes/drone_source/README.md) into
# camera poses; the gate picks key images; SIFT, matcher, five-point and triangulator make
# point clouds. Note: the excerpt's 4.7 s are static (the MAV sits still), so this run yields
# one key image and no cloud; point it at a full EuRoC sequence with --set source.dataset=...
#
#   dfg run graphs/vision_euroc.yaml
#   dfg run graphs/vision_euroc.yaml --set source.dataset=/data/V1_01_easy
graph: vision_euroc
description: EuRoC frames and IMU -> key images -> SIFT -> matches -> five-point -> points
clock: deterministic
nodes:
  source:
    type: drone_source
    params: {backend: dataset, dataset: ../../shared/data/euroc_v1_01_easy_micro, base_dir: "", replay_span: images}
  pose:
    type: pose_integrator
    inputs: {imu: {from: source/imu, queue: 1024}}
  gate:
    type: key_image_gate
    inputs:
      image: {from: source/image, queue: 8}
      pose: {from: pose/pose, queue: 1024}
    params: {min_baseline: 0.2}
  sift:
    type: sift
    inputs: {key_image: gate/key_image}
  matcher:
    type: matcher
    inputs: {features: sift/features}
  five_point:
    type: five_point
    inputs: {matches: matcher/matches}
  triangulator:
    type: triangulator
    inputs: {relative_pose: five_point/relative_pose}
