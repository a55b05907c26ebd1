# tello: DJI/Ryze Tello SDK 2.0 over UDP (command/rc on 8889, state on 8890, H.264 video on 11111).
dfg_add_node(NAME tello SOURCES tello.cpp tello_protocol.cpp tello_video.cpp udp_socket.cpp
             LIBS dfg_drivers)
dfg_add_node_test(NAME tello SOURCES test/tello_test.cpp test/tello_video_test.cpp LIBS opencv_imgproc
                  TIMEOUT 120)
