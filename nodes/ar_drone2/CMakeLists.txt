# ar_drone2: Parrot AR.Drone 2.0 (navdata UDP 5554, AT commands UDP 5556, PaVE/H.264 video TCP
# 5555 decoded by dfg_drivers' libavcodec decoder).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
dfg_add_node(NAME ar_drone2
  SOURCES ar_drone2.cpp navdata.cpp at_commands.cpp config_session.cpp pave.cpp
  LIBS dfg_drivers opencv_core)
dfg_add_node_test(NAME ar_drone2
  SOURCES test/protocol_test.cpp test/node_test.cpp test/video_test.cpp
  LIBS opencv_imgproc opencv_imgcodecs
  TIMEOUT 120)
dfg_validate_graphs(GRAPHS ar_drone2_assisted ar_drone2_teleop
  NEEDS teleop pose_integrator key_image_gate sift matcher five_point triangulator bpa map query_server controller flight_log)
