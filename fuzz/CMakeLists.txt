# libFuzzer targets (DFG_FUZZ=ON, clang): bad input for the graph loader, the scene loader, every
# DDS message decode, the occupancy map's bytes, and the image/IMU inputs of the first nodes. See README.md.
#
# Each target is built only when the code it fuzzes is part of this build (DFG_NODES, Cyclone DDS).
# `fuzz_all` builds every one that is.
add_custom_target(fuzz_all)

function(dfg_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE dfg::framework ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  dfg_set_warnings(${name})
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
  add_dependencies(fuzz_all ${name})
endfunction()

# The graph loader and validator, against the contracts of the plugins built here (demo nodes and
# whichever vision nodes DFG_NODES holds).
set(_plugins "")
foreach(p demo drone_source pose_integrator key_image_gate sift)
  if(TARGET dfg_${p})
    list(APPEND _plugins dfg_${p})
  endif()
endforeach()
dfg_add_fuzzer(fuzz_graph_loader SOURCES graph_loader_fuzzer.cpp DEPENDS ${_plugins})

if(TARGET dfg_sim)
  dfg_add_fuzzer(fuzz_scene_loader SOURCES scene_loader_fuzzer.cpp LIBS dfg_sim)
endif()
if(TARGET dfg_pose_integrator_obj)
  dfg_add_fuzzer(fuzz_pose_integrator SOURCES pose_integrator_fuzzer.cpp LIBS dfg_pose_integrator_obj)
endif()
if(TARGET dfg_key_image_gate_obj)
  dfg_add_fuzzer(fuzz_key_image_gate SOURCES key_image_gate_fuzzer.cpp LIBS dfg_key_image_gate_obj)
endif()
if(TARGET dfg_sift_obj)
  dfg_add_fuzzer(fuzz_sift SOURCES sift_fuzzer.cpp LIBS dfg_sift_obj)
endif()

# The occupancy map's bytes (libs/map_io), read by the query server and the map quality node.
if(TARGET dfg_map_io)
  dfg_add_fuzzer(fuzz_map_io SOURCES map_io_fuzzer.cpp LIBS dfg::map_io)
endif()

# Every DDS codec's decode, from CDR bytes as they arrive on the wire or in an MCAP file.
if(TARGET dfg::record)
  dfg_add_fuzzer(fuzz_dds_decode SOURCES dds_decode_fuzzer.cpp LIBS dfg::record dfg::msg_dds)
  # Writes the seed corpus fuzz/corpus/dds_decode/ (one encoded sample per type and codec).
  add_executable(fuzz_dds_seeds dds_seeds.cpp)
  target_link_libraries(fuzz_dds_seeds PRIVATE dfg::record dfg::msg_dds)
  target_include_directories(fuzz_dds_seeds PRIVATE ${PROJECT_SOURCE_DIR}/test/dds)
  set_target_properties(fuzz_dds_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  dfg_set_warnings(fuzz_dds_seeds)
endif()

# What a live-view client sends (libs/view's Foxglove WebSocket protocol parser). The parser's
# one source file is compiled in, not the view library, which needs websocketpp and OpenCV.
find_package(nlohmann_json QUIET)
if(TARGET nlohmann_json::nlohmann_json)
  dfg_add_fuzzer(fuzz_view_protocol
    SOURCES view_protocol_fuzzer.cpp ${PROJECT_SOURCE_DIR}/libs/view/src/protocol.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_include_directories(fuzz_view_protocol PRIVATE ${PROJECT_SOURCE_DIR}/libs/view/include)
endif()
