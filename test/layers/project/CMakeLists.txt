# A project of stand-in targets (configured, never built) for the layer check's tests: CASE picks
# which rule one target breaks ("clean": none).
cmake_minimum_required(VERSION 3.22)
project(dfg_layers_check LANGUAGES CXX)
include(${DFG_ROOT}/cmake/dfg_layers.cmake)

set(empty ${CMAKE_CURRENT_SOURCE_DIR}/empty.cpp)
add_library(dfg_framework SHARED ${empty})
add_subdirectory(lib)
add_subdirectory(node_a)
add_subdirectory(node_b)

if(CASE STREQUAL "node_links_node")
  target_link_libraries(dfg_a_obj PUBLIC dfg_b_obj)
elseif(CASE STREQUAL "node_includes_node")
  target_include_directories(dfg_a_obj PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node_b)
elseif(CASE STREQUAL "library_links_node")
  target_link_libraries(dfg_shared PUBLIC dfg_b_obj)
elseif(CASE STREQUAL "library_includes_node")
  target_include_directories(dfg_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node_a)
elseif(CASE STREQUAL "framework_links_library")
  target_link_libraries(dfg_framework PRIVATE dfg_shared)
elseif(NOT CASE STREQUAL "clean")
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()

dfg_check_layers(FRAMEWORK dfg_framework LIBRARIES dfg_shared NODES a b)
message(STATUS "layers: clean")
