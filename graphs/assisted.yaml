# Assisted flight in the simulator, the best configuration measured (docs/evaluation.md,
# experiment 5, "Baseline axis, repeated texture and repeated views"): the main graph's pipeline
# (depth filter with the camera's drift correction) with a stricter match ambiguity and the
# update spacing, and a controller that checks the body's corridor, stops at the distance its
# speed needs, remembers an obstacle the map loses and makes its baseline motion along a
# diagonal (45 deg between up and down and side to side). The scripted operator flies at the
# obstacle; the drone stops and hovers until reset.
#
#   dfg run graphs/assisted.yaml --set source.scene=scenes/assisted_lamp_post.yaml
#   python3 tools/eval/assisted.py --graph graphs/assisted.yaml --tag _assisted --jobs 2
#
# Why each setting, and what it costs elsewhere: the diagonal baseline lets the depth filter
# measure vertical edges (a post, a bar) and horizontal ones (a cable) straight ahead, which up
# and down, or side to side, leave along the epipolar lines; sideways motion lowers look-first
# flights' clearance; the margin and spacing drop aliased points on repeated texture, but slow look-first
# flights (nodes/controller/README.md "Baseline axis", nodes/depth_filter/README.md); a
# reference every other frame seeds what comes into view at once (an obstacle that appears is
# found in about 1 s instead of 2), but its seeds expire before far points converge, which
# leaves look-first flights' corridors unknown (docs/evaluation.md, "References every other frame");
# so the main pipeline's fill references are off here (fill_frames 0: with a reference every
# other frame there is nothing for them to add, and this is the configuration measured).
graph: assisted
description: assisted flight towards one obstacle, main pipeline, corridor check, stopping distance, diagonal baseline
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    params: {backend: sim, seed: 1, fps: 10, scene: scenes/assisted_textured_pylon.yaml}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense_vision.yaml
    params: {ambiguity_margin: 0.1, min_update_spacing: 0.02, reference_max_frames: 2, fill_frames: 0}
    inputs:
      imu: {from: source/imu, queue: 64}
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag. d_stop = 1.2 m + v * (0.2 + 0.4) s: 1.5 m at 0.5 m/s.
    # stop_standoff 1.35 (default 1.2, from the camera): the band the drone is to stop in is
    # 1.2-2.0 m from its body's surface; set on the thesis' four obstacles (40 of 40 in the band
    # against 37), checked on the lamp post, the fence and the cable (29 of 30 against 29).
    # obstacle_memory_s 1.0: an obstacle found is kept while later checks lose it (a thin one's
    # cell is crossed by rays to what lies behind it); 1 s covers (d_crit - d_stop) / v = 0.7 s.
    # Seeds 1-20 on the seven obstacles: the nearest stop 1.30 m instead of 1.13 m, 138 of 140
    # in the band either way (docs/evaluation.md, "Obstacle memory").
    params: {mode: assisted, d_crit: 2.0, check: corridor, corridor_min_cells: 3,
             stop: distance, stop_standoff: 1.35, obstacle_memory_s: 1.0, baseline_amplitude: 0.4,
             baseline_axis_deg: 45, assisted_baseline: true}
    inputs:
      pose: {from: pipeline/pose, queue: 4, policy: drop_oldest}
      operator_cmd: source/operator_cmd
    clients: {map: pipeline/collision_check}
  log:
    type: flight_log
    inputs:
      truth: source/ground_truth
      estimate: pipeline/pose
      truth_state: source/truth_state
      cmd: controller/cmd
      state: controller/state
    params: {file: ""}
