# dfg_drivers: code shared by the real-drone nodes (tello, ar_drone2): the take-off / land / hover
# policy (FlightPolicy), H.264 decoding with FFmpeg's libavcodec, the camera calibration file,
# non-blocking sockets and a periodic sender thread. A library, not part of framework/ (the core
# does not depend on FFmpeg).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DFG_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavutil libswscale)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# dfg::msg for the message types (dfg_msg/image.hpp).
dfg_add_library(NAME drivers
  SOURCES src/h264_decoder.cpp src/camera_calibration.cpp src/camera_model.cpp
          src/image_message.cpp src/sockets.cpp src/periodic_thread.cpp src/flight_policy.cpp
  LIBS dfg::framework dfg::msg opencv_core
  PRIVATE_LIBS PkgConfig::DFG_FFMPEG
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

dfg_add_library_test(NAME drivers TIMEOUT 120
  SOURCES test/h264_decoder_test.cpp test/camera_calibration_test.cpp test/camera_model_test.cpp
          test/periodic_thread_test.cpp test/flight_policy_test.cpp
  LIBS opencv_imgproc PkgConfig::DFG_FFMPEG)

if(DFG_BUILD_BENCHMARKS)
  add_executable(bench_drivers bench/h264_decoder_bench.cpp)
  target_include_directories(bench_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(bench_drivers PRIVATE dfg_drivers opencv_imgproc PkgConfig::DFG_FFMPEG
                                              benchmark::benchmark)
  set_target_properties(bench_drivers PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endif()
