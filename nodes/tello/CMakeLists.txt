# tello: DJI/Ryze Tello SDK 2.0 over UDP (command/rc on 8889, state on 8890, H.264 video on 11111).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
dfg_add_node(NAME tello SOURCES tello.cpp tello_protocol.cpp tello_video.cpp
             LIBS dfg_drivers opencv_imgproc)
dfg_add_node_test(NAME tello SOURCES test/tello_test.cpp test/tello_video_test.cpp LIBS opencv_imgproc
                  TIMEOUT 120)
dfg_validate_graphs(GRAPHS tello_assisted tello_teleop
  NEEDS teleop pose_integrator key_image_gate sift matcher five_point triangulator bpa map query_server controller)
