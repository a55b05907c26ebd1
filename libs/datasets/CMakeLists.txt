# dfg_datasets: readers of recorded datasets (EuRoC MAV, TUM RGB-D): image and IMU indexes,
# camera intrinsics and extrinsics, ground-truth trajectories. Images are decoded by the caller
# (TUM's reader reads one image header to check the stated image size).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
dfg_add_library(NAME datasets
  SOURCES src/recording.cpp src/euroc.cpp src/tum.cpp
  LIBS dfg::framework dfg::msg dfg::geometry
  PRIVATE_LIBS yaml-cpp opencv_core opencv_imgcodecs
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
dfg_add_library_test(NAME datasets SOURCES test/datasets_test.cpp LIBS opencv_core opencv_imgcodecs)
