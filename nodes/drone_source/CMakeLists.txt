# drone_source: the closed-loop flight simulator (default; libs/sim) and dataset replay (EuRoC,
# TUM RGB-D; libs/datasets), as one source node.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

dfg_add_node(NAME drone_source
  SOURCES drone_source.cpp sim_backend.cpp dataset_backend.cpp paths.cpp
  LIBS dfg::sim dfg::datasets yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

# The shipped scenes (and the real data, where the tree has ../shared/data beside it) where the
# plugin looks for them (paths.hpp): <build>/share/dfg beside <build>/plugins, as an installation
# has <prefix>/share/dfg beside <prefix>/lib/dfg/plugins. Links, so that editing a scene needs no
# rebuild; DFG_DATA_DIR names another data folder.
set(DFG_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "real data (EuRoC, TUM excerpts) linked as <build>/share/dfg/data when it exists")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/dfg)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/graphs/scenes ${CMAKE_BINARY_DIR}/share/dfg/scenes SYMBOLIC)
if(IS_DIRECTORY "${DFG_DATA_DIR}")
  get_filename_component(dfg_data_real "${DFG_DATA_DIR}" REALPATH)
  file(CREATE_LINK ${dfg_data_real} ${CMAKE_BINARY_DIR}/share/dfg/data SYMBOLIC)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/graphs/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/dfg)

dfg_add_node_test(NAME drone_source
  SOURCES test/render_test.cpp test/imu_test.cpp test/dynamics_test.cpp test/dataset_test.cpp
          test/scene_test.cpp test/node_test.cpp
  LIBS opencv_calib3d)
dfg_add_node_bench(NAME drone_source SOURCES bench/drone_source_bench.cpp)
