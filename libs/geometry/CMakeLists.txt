# dfg_geometry: the small fixed-size vector, matrix, rigid-transform and quaternion types the
# simulator and the dataset readers compute in (header-only vectors; quaternions in src/), and
# the checked reading of pose messages into Eigen that the vision nodes share (pose_msg.hpp).
find_package(Eigen3 REQUIRED NO_MODULE)
dfg_add_library(NAME geometry SOURCES src/quat.cpp LIBS dfg::framework dfg::msg Eigen3::Eigen)
dfg_add_library_test(NAME geometry SOURCES test/geometry_test.cpp)
