# drone_source: the closed-loop flight simulator (default; libs/sim) and dataset replay (EuRoC,
# TUM RGB-D; libs/datasets), as one source node.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

dfg_add_node(NAME drone_source
  SOURCES drone_source.cpp sim_backend.cpp dataset_backend.cpp paths.cpp
  LIBS dfg::sim dfg::datasets yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(dfg_drone_source_obj PRIVATE DFG_DRONE_SOURCE_REPO="${PROJECT_SOURCE_DIR}")

dfg_add_node_test(NAME drone_source
  SOURCES test/render_test.cpp test/imu_test.cpp test/dynamics_test.cpp test/dataset_test.cpp
          test/scene_test.cpp test/node_test.cpp
  LIBS opencv_calib3d)
dfg_add_node_bench(NAME drone_source SOURCES bench/drone_source_bench.cpp)
