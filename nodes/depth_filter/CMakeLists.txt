# depth_filter: multi-frame semi-dense probabilistic depth filter (SVO / REMODE style).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

dfg_add_node(NAME depth_filter
  SOURCES depth_filter.cpp seed.cpp epipolar_search.cpp
  LIBS dfg::geometry Eigen3::Eigen opencv_core opencv_imgproc
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

# The accuracy tests render scenes with the simulator's ray caster (true depth per pixel).
dfg_add_node_test(NAME depth_filter
  SOURCES test/seed_test.cpp test/depth_filter_test.cpp
  LIBS dfg::sim)

dfg_add_node_bench(NAME depth_filter SOURCES bench/depth_filter_bench.cpp LIBS dfg::sim)

# graphs/dense.yaml (the main flight with this node's pipeline) must validate against the nodes
# as built (nodes/CMakeLists.txt defines the function; it registers nothing where one is missing).
dfg_validate_graphs(GRAPHS dense eval_response_dense eval_assisted_dense
  NEEDS controller depth_filter drone_source flight_log key_image_gate map pose_integrator
        query_server)
dfg_validate_graphs(GRAPHS eval_map_quality_dense
  NEEDS controller depth_filter drone_source flight_log key_image_gate map map_quality
        pose_integrator query_server)
dfg_validate_graphs(GRAPHS eval_map_quality_true_poses
  NEEDS controller depth_filter drone_source flight_log key_image_gate map map_quality
        query_server)
dfg_validate_graphs(GRAPHS eval_response_true_poses
  NEEDS controller depth_filter drone_source flight_log key_image_gate map query_server)
