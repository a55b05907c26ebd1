# map_quality: evaluation node (docs/evaluation.md, experiment 7): the map against a map of the
# simulator's true depth images at the true poses.
find_package(octomap REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
dfg_add_node(NAME map_quality
  SOURCES map_quality.cpp
  LIBS dfg::map_io ${OCTOMAP_LIBRARIES} Eigen3::Eigen opencv_core opencv_calib3d
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
dfg_add_node_test(NAME map_quality SOURCES test/map_quality_test.cpp)
