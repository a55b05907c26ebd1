# flow_matcher: correspondences between consecutive key images from optical-flow tracks
# (pyramidal Lucas-Kanade), for weak and thin structure where descriptors fail.
find_package(OpenCV REQUIRED COMPONENTS core imgproc video)
dfg_add_node(NAME flow_matcher SOURCES flow_matcher.cpp
             LIBS opencv_core opencv_imgproc opencv_video
             SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc video imgcodecs calib3d)
dfg_add_node_test(NAME flow_matcher SOURCES test/flow_matcher_test.cpp
                  LIBS opencv_imgcodecs opencv_calib3d dfg::datasets)
