# triangulator: 3D points from a refined key image pair (thesis 4.2.3).
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
dfg_add_node(NAME triangulator SOURCES triangulator.cpp
             LIBS opencv_core opencv_calib3d Eigen3::Eigen
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
dfg_add_node_test(NAME triangulator SOURCES test/triangulator_test.cpp)
dfg_add_node_bench(NAME triangulator SOURCES bench/triangulator_bench.cpp)
