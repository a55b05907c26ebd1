# key_image_gate: key images by the baseline criterion (thesis 4.1), pose interpolation,
# undistortion with precomputed maps.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)

dfg_add_node(NAME key_image_gate
  SOURCES key_image_gate.cpp pose_buffer.cpp undistorter.cpp
  LIBS dfg::geometry Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

dfg_add_node_test(NAME key_image_gate SOURCES test/key_image_gate_test.cpp LIBS opencv_imgcodecs)

dfg_add_node_bench(NAME key_image_gate SOURCES bench/key_image_gate_bench.cpp LIBS opencv_imgcodecs)
