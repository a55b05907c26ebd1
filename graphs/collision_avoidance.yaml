# The main job: monocular collision avoidance on a simulated flight, in the configuration that
# measured best (docs/evaluation.md, experiments 3-7 and "Beyond the thesis").
#
# The simulated AR.Drone (20 fps camera at 640x360, 170 Hz navdata, a 25 Hz ultrasonic altimeter)
# starts 2 m in front of two textured pylons (thesis 6.5). The pipeline
# (graphs/pipeline/dense_vision.yaml): the navdata and the altimeter give the IMU pose
# (pose_integrator); every camera frame corrects its drift (visual_correction: corners tracked
# into fixed landmarks, PnP, an error-state Kalman filter) and updates a semi-dense depth filter
# (depth_filter: inverse depth per edge pixel over many frames, a point published only once
# converged; what comes into view is seeded at once by its fill references); the points go into
# an OctoMap that the query server checks. The controller (mode look_first) flies only where
# its camera has looked: every 0.1 s it checks the corridor its body sweeps straight ahead,
# flies on when it is known free, hovers and looks while it is unexplored, and turns to the next
# heading when it is blocked; its velocity commands go back to the simulator (a feedback loop).
# Measured over six seeds in each of three rooms (the pylons, a column beside a box, a gap
# between two boxes): 6/6 past the obstacles without a collision, median 13-15 s to pass, at
# least 0.39 m from every obstacle, against 2/6 with 3 collisions for the thesis' own chain and
# controller (graphs/thesis.yaml) on the pylons.
#
# 20 fps, where the thesis streamed 10 (to spare its Wi-Fi link; the AR.Drone 2.0 streams up to
# 30): the depth filter gets twice the measurements a second, and an obstacle that appears
# 1.75 m ahead is found in 0.75 / 0.92 s instead of 1.20 / 1.25 s (experiment 3's two motions);
# the drone decides 44 ms after a capture instead of 94 (p50, live). It costs map quality: more
# of the map's cells are phantoms (consecutive frames see nearly the same view, and their
# matches, right or wrong, repeat), which the corridor's three-cell rule absorbs here; the
# assisted graph (graphs/assisted.yaml), which stops for them, stays at 10 fps
# (docs/evaluation.md, "A 20 fps camera"). The depth filter's frame-counted parameters keep
# their times: a reference at most 20 frames (1 s) old, a fill reference every 4th frame.
#
# Deterministic clock: simulated time, identical on every run; the pipeline's nodes carry fixed
# per-node costs (`latency`) so that response times stay honest.
#
#   dfg run graphs/collision_avoidance.yaml
#   dfg run graphs/collision_avoidance.yaml --set pipeline.depth.min_observations=8 --trace trace.json
graph: collision_avoidance
description: depth filter with the visual drift correction, autonomous forward flight past two pylons, simulated
clock: deterministic
on_error: drop
nodes:
  source:
    type: drone_source
    # altitude_hold_tau: the AR.Drone holds its altitude on its ultrasonic sensors (thesis 3.2);
    # without it the simulated gusts add up to tens of centimetres of altitude drift in a
    # flight of a minute of baseline motions (it put the drone on the floor)
    # 60 s: the thesis' controller needed about 14 decisions (baseline motion, then a step) to
    # pass the pylons; look_first passes them in 13-15 s and flies on (docs/evaluation.md,
    # experiment 4)
    params: {backend: sim, seed: 1, fps: 20, duration: 60, altitude_hold_tau: 1.0}
    inputs:
      cmd: controller/cmd
  pipeline:
    include: pipeline/dense_vision.yaml
    params: {reference_max_frames: 20, fill_frames: 4}
    inputs:
      imu: {from: source/imu, queue: 64}
      height: {from: source/height, queue: 16}  # the altimeter, fused into the pose
      image: {from: source/image, queue: 4, policy: drop_oldest}
      map_reset: controller/map_reset
  controller:
    type: controller
    # baseline_amplitude: the commanded +-0.4 m becomes about +-0.2 m of motion through the
    # simulated drone's velocity lag: the parallax the depth filter needs, while it flies too.
    # check corridor: the body's radius 0.25 m plus a margin of 0.35 m, 3 occupied cells block
    # (a lone phantom point does not). unknown_rate_max 0.5: the semi-dense map leaves a quarter
    # to a third of a corridor it has looked at unknown (space between the rays it carved), a
    # heading it has just turned to is 0.99-1.0 unknown (docs/evaluation.md, experiment 4).
    params:
      mode: look_first
      d_crit: 2.0
      baseline_amplitude: 0.4
      check: corridor
      clearance_margin: 0.35
      corridor_min_cells: 3
      unknown_rate_max: 0.5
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
