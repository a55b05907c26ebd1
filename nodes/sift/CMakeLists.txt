# sift: keypoints + descriptors of key images (thesis 4.2.1).
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)
dfg_add_node(NAME sift SOURCES sift.cpp
             LIBS opencv_core opencv_imgproc opencv_features2d
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d imgcodecs calib3d)
dfg_add_node_test(NAME sift SOURCES test/sift_test.cpp LIBS opencv_imgcodecs opencv_calib3d)
dfg_add_node_bench(NAME sift SOURCES bench/sift_bench.cpp LIBS opencv_imgcodecs)
