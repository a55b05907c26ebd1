# dfg_view: what a person sees of a running graph in Foxglove or Lichtblick. The node outputs as
# ROS 2 messages (JPEG images, point clouds, the map's occupied cells, poses, transforms, paths,
# the controller's state as log lines, numbers to plot), served live over the Foxglove WebSocket
# protocol (`dfg run --view`) or written into an MCAP recording (`--record F --profile view`).
# Needs websocketpp + standalone asio (Debian: libwebsocketpp-dev libasio-dev) and the MCAP
# writer of dfg_record; without them dfg is built without the view.
find_path(DFG_WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
find_path(DFG_ASIO_INCLUDE asio.hpp)
if(NOT DFG_WEBSOCKETPP_INCLUDE OR NOT DFG_ASIO_INCLUDE OR NOT TARGET dfg::record)
  message(STATUS "dfg: no live view (dfg_view): needs libwebsocketpp-dev, libasio-dev and dfg_record")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)

dfg_add_library(NAME view
  SOURCES src/cdr_writer.cpp src/ros2_types.cpp src/output_view.cpp src/protocol.cpp
          src/view_server.cpp src/graph_view.cpp src/view_recording.cpp
  LIBS dfg::framework dfg::msg dfg::record
  PRIVATE_LIBS dfg::geometry dfg::map_io opencv_core opencv_imgproc opencv_imgcodecs
               nlohmann_json::nlohmann_json Threads::Threads
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS} ${DFG_WEBSOCKETPP_INCLUDE} ${DFG_ASIO_INCLUDE})

dfg_add_library_test(NAME view TIMEOUT 120
  SOURCES test/cdr_reader.hpp test/protocol_test.cpp test/output_view_test.cpp
          test/view_server_test.cpp test/graph_view_test.cpp
  LIBS dfg::map_io opencv_imgcodecs nlohmann_json::nlohmann_json)

dfg_add_library_bench(NAME view SOURCES bench/view_bench.cpp
  LIBS opencv_imgcodecs opencv_imgproc)
if(TARGET bench_lib_view)
  target_include_directories(bench_lib_view PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
endif()
