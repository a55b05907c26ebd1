# matcher: ratio test + back-matching between consecutive key images (thesis 4.2.1).
find_package(OpenCV REQUIRED COMPONENTS core features2d imgcodecs calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
dfg_add_node(NAME matcher SOURCES ratio_matcher.cpp brute_force.cpp
             LIBS opencv_core opencv_features2d Eigen3::Eigen
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
# the distance-matrix scans are written to be vectorized: give them -O3 in every build type
set_source_files_properties(brute_force.cpp PROPERTIES COMPILE_OPTIONS "-O3")
dfg_add_node_test(NAME matcher SOURCES test/ratio_matcher_test.cpp LIBS opencv_imgcodecs opencv_calib3d
                  dfg::datasets)
dfg_add_node_bench(NAME matcher SOURCES bench/matcher_bench.cpp LIBS opencv_imgcodecs opencv_calib3d)
