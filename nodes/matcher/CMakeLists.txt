# matcher: ratio test + back-matching between consecutive key images (thesis 4.2.1).
find_package(OpenCV REQUIRED COMPONENTS core features2d imgcodecs calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
dfg_add_node(NAME matcher SOURCES matcher.cpp l2_matcher.cpp hamming_matcher.cpp opencv_match.cpp
             LIBS opencv_core opencv_features2d Eigen3::Eigen
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
# the distance-matrix scans (ratio_test.hpp, inlined into these) are written to be vectorized:
# give them -O3 in every build type
set_source_files_properties(l2_matcher.cpp hamming_matcher.cpp opencv_match.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3")
dfg_add_node_test(NAME matcher SOURCES test/matcher_test.cpp LIBS opencv_imgcodecs opencv_calib3d
                  dfg::datasets)
dfg_add_node_bench(NAME matcher SOURCES bench/matcher_bench.cpp LIBS opencv_imgcodecs opencv_calib3d)
