# dfg_drivers: code shared by the real-drone nodes (tello, ardrone): H.264 decoding with FFmpeg's
# libavcodec, the camera calibration file, non-blocking sockets and a periodic sender thread. A
# static library outside framework/ (the core does not depend on FFmpeg) and outside nodes/ (every
# folder there is a plugin).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DFG_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavutil libswscale)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(dfg_drivers STATIC src/h264_decoder.cpp src/camera_calibration.cpp src/camera_model.cpp
                               src/image_message.cpp src/sockets.cpp src/periodic_thread.cpp)
target_include_directories(dfg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(dfg_drivers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# dfg::framework for the message types only (dfg/msg/image.hpp).
target_link_libraries(dfg_drivers PUBLIC dfg::framework opencv_core PRIVATE PkgConfig::DFG_FFMPEG)
dfg_set_warnings(dfg_drivers)

if(DFG_BUILD_TESTS)
  add_executable(test_drivers test/h264_decoder_test.cpp test/camera_calibration_test.cpp
                              test/camera_model_test.cpp test/periodic_thread_test.cpp)
  target_link_libraries(test_drivers PRIVATE dfg_drivers opencv_imgproc PkgConfig::DFG_FFMPEG GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_drivers PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dfg_set_warnings(test_drivers)
  add_test(NAME test_drivers COMMAND test_drivers)
  set_tests_properties(test_drivers PROPERTIES LABELS "unit;drivers" TIMEOUT 120)
endif()

if(DFG_BUILD_BENCHMARKS)
  add_executable(bench_drivers bench/h264_decoder_bench.cpp)
  target_include_directories(bench_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(bench_drivers PRIVATE dfg_drivers opencv_imgproc PkgConfig::DFG_FFMPEG
                                              benchmark::benchmark)
  set_target_properties(bench_drivers PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endif()
