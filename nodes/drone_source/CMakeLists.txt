# drone_source: the closed-loop flight simulator (default) and dataset replay (EuRoC, TUM RGB-D).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

# The built-in default scene is graphs/scenes/pylons.yaml, embedded at build time so that the
# simulator needs no file outside the plugin.
set(_default_scene ${PROJECT_SOURCE_DIR}/graphs/scenes/pylons.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default_scene})
file(READ ${_default_scene} DFG_DEFAULT_SCENE)
configure_file(default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

dfg_add_node(NAME drone_source
  SOURCES drone_source.cpp sim_backend.cpp dataset_backend.cpp scene.cpp scene_loader.cpp texture.cpp
          renderer.cpp camera_model.cpp dynamics.cpp imu_model.cpp recording.cpp dataset_euroc.cpp
          dataset_tum.cpp paths.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  LIBS yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(dfg_drone_source_obj PRIVATE DFG_DRONE_SOURCE_REPO="${PROJECT_SOURCE_DIR}")

dfg_add_node_test(NAME drone_source
  SOURCES test/render_test.cpp test/imu_test.cpp test/dynamics_test.cpp test/dataset_test.cpp
          test/scene_test.cpp test/node_test.cpp
  LIBS opencv_calib3d)
dfg_add_node_bench(NAME drone_source SOURCES bench/drone_source_bench.cpp)
