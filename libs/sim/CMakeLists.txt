# dfg_sim: the closed-loop flight simulator (scene files, procedural textures, a ray-cast
# renderer, the AR.Drone's dynamics and its IMU/navdata model), used by the drone_source node and
# testable and benchmarkable without it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

# The built-in default scene is graphs/scenes/pylons.yaml, embedded at build time so that the
# simulator needs no file outside its binary.
set(_default_scene ${PROJECT_SOURCE_DIR}/graphs/scenes/pylons.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default_scene})
file(READ ${_default_scene} DFG_DEFAULT_SCENE)
configure_file(src/default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

dfg_add_library(NAME sim
  SOURCES src/scene.cpp src/scene_loader.cpp src/texture.cpp src/texture_cache.cpp src/renderer.cpp src/camera_model.cpp
          src/dynamics.cpp src/imu_model.cpp src/altitude_sensor.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  LIBS dfg::framework dfg::msg dfg::geometry opencv_core
  PRIVATE_LIBS yaml-cpp opencv_imgproc opencv_imgcodecs
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
dfg_add_library_test(NAME sim SOURCES test/scene_loader_test.cpp test/renderer_test.cpp
                               test/altitude_sensor_test.cpp)
dfg_add_library_bench(NAME sim SOURCES bench/sim_bench.cpp)
