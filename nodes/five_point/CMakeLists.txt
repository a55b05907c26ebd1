# five_point: relative pose refinement of key image pairs (thesis 4.2.2).
find_package(OpenCV REQUIRED COMPONENTS core calib3d features2d imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)
dfg_add_node(NAME five_point SOURCES five_point.cpp pose_refinement.cpp
             LIBS opencv_core opencv_calib3d Eigen3::Eigen
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
dfg_add_node_test(NAME five_point SOURCES test/five_point_test.cpp
                  LIBS opencv_features2d opencv_imgcodecs dfg::datasets)
dfg_add_node_bench(NAME five_point SOURCES bench/five_point_bench.cpp)
