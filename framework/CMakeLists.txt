# libdfg: the generic framework. It knows nothing about drones: the application's messages are
# libs/msg's.
file(READ ${PROJECT_SOURCE_DIR}/schemas/graph.schema.json DFG_GRAPH_SCHEMA)
configure_file(src/graph_schema.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/graph_schema.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/graph.schema.json)

# The version header, from project(dfg VERSION ...): in a build-tree include folder of its own,
# installed beside the other public headers.
configure_file(include/dfg/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/dfg/version.hpp @ONLY)

add_library(dfg_framework SHARED
  src/yaml_value.cpp
  src/graph_loader.cpp
  src/graph_render.cpp
  src/value.cpp
  src/contract.cpp
  src/catalog.cpp
  src/input_set.cpp
  src/params_resolve.cpp
  src/node_env.cpp
  src/testing.cpp
  src/executor/executor.cpp
  src/executor/node_context.cpp
  src/executor/live_scheduler.cpp
  src/executor/deterministic_scheduler.cpp
  src/executor/trace_writer.cpp
  src/executor/metrics_format.cpp
)
add_library(dfg::framework ALIAS dfg_framework)
set_target_properties(dfg_framework PROPERTIES OUTPUT_NAME dfg VERSION ${PROJECT_VERSION} SOVERSION 0
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(dfg_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dfg_framework PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated src)
target_link_libraries(dfg_framework
  PUBLIC spdlog::spdlog Threads::Threads
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(dfg_framework PRIVATE
  DFG_BUILD_PLUGIN_DIR="${DFG_PLUGIN_BUILD_DIR}"
  DFG_BUILD_DIR="${CMAKE_BINARY_DIR}"
  DFG_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schemas")
dfg_set_warnings(dfg_framework)
install(TARGETS dfg_framework EXPORT dfgTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/dfg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/dfg/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dfg)

# The Cyclone DDS transport, its own library (libdfg_dds; skipped when Cyclone DDS is absent).
add_subdirectory(dds)
add_subdirectory(record)  # MCAP record/replay (libdfg_record), on top of the DDS codecs
