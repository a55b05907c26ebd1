# visual_correction: the IMU pose's drift corrected by tracked landmarks (PnP) in an
# error-state Kalman filter.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc video calib3d features2d)

dfg_add_node(NAME visual_correction
  SOURCES visual_correction.cpp drift_filter.cpp landmark_tracker.cpp
  LIBS dfg::geometry Eigen3::Eigen opencv_core opencv_imgproc opencv_video opencv_calib3d opencv_features2d
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

# Synthetic drift processes for the filter; frames rendered by the simulator's ray caster at true
# poses, with the IMU pose drifting, for the node.
dfg_add_node_test(NAME visual_correction
  SOURCES test/drift_filter_test.cpp test/visual_correction_test.cpp
  LIBS dfg::sim)

dfg_add_node_bench(NAME visual_correction SOURCES bench/visual_correction_bench.cpp LIBS dfg::sim)

# graphs/collision_avoidance.yaml (the main job: the depth-filter flight with the correction) and
# eval_drift.yaml (experiment 6's drift rows) must validate against the nodes as built.
dfg_validate_graphs(GRAPHS collision_avoidance eval_assisted_dense_vision eval_response_dense_vision
  NEEDS controller depth_filter drone_source flight_log key_image_gate map pose_integrator
        query_server visual_correction)
dfg_validate_graphs(GRAPHS eval_map_quality_dense_vision
  NEEDS controller depth_filter drone_source flight_log key_image_gate map map_quality
        pose_integrator query_server visual_correction)
dfg_validate_graphs(GRAPHS thesis_vision
  NEEDS bpa controller drone_source five_point flight_log key_image_gate map matcher
        pose_integrator query_server sift triangulator visual_correction)
dfg_validate_graphs(GRAPHS eval_drift
  NEEDS drone_source key_image_gate pose_integrator visual_correction)
