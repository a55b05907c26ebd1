# dfg-calibrate: camera calibration from a chessboard video or image folder (OpenCV), writing the
# calibration file of dfg_drivers that the drone nodes read.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
if(NOT TARGET CLI11::CLI11)
  message(STATUS "dfg-calibrate not built: CLI11 not found (Debian: libcli11-dev)")
  return()
endif()
add_library(dfg_calibrate_lib STATIC chessboard_calibration.cpp)
target_include_directories(dfg_calibrate_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(dfg_calibrate_lib SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(dfg_calibrate_lib PUBLIC dfg_drivers opencv_core opencv_imgproc opencv_calib3d)
dfg_set_warnings(dfg_calibrate_lib)

add_executable(dfg_calibrate calibrate_main.cpp)
set_target_properties(dfg_calibrate PROPERTIES OUTPUT_NAME dfg-calibrate
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(dfg_calibrate PRIVATE dfg_calibrate_lib CLI11::CLI11 opencv_imgcodecs opencv_videoio)
dfg_set_warnings(dfg_calibrate)
install(TARGETS dfg_calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(DFG_BUILD_TESTS)
  add_executable(test_calibrate test/calibrate_test.cpp)
  target_link_libraries(test_calibrate PRIVATE dfg_calibrate_lib opencv_imgcodecs opencv_videoio
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_calibrate PRIVATE DFG_CALIBRATE_EXE="$<TARGET_FILE:dfg_calibrate>")
  dfg_set_warnings(test_calibrate)
  add_test(NAME test_calibrate COMMAND test_calibrate)
  set_tests_properties(test_calibrate PROPERTIES LABELS "unit;tools" TIMEOUT 300)
endif()
