# Every folder with a CMakeLists.txt is one node plugin. DFG_NODES (a ;-list of folder names)
# builds a subset, e.g. -DDFG_NODES="demo;sift" for a quick build.
# dfg_validate_graphs(GRAPHS g... NEEDS node...): a ctest `validate_<g>` per graphs/<g>.yaml
# (label cli), registered only where every node folder the graphs use is built (all nodes, or
# a DFG_NODES list that holds them; folders are configured in name order, so a TARGET check in
# a node's folder would not see the later ones).
function(dfg_validate_graphs)
  cmake_parse_arguments(V "" "" "GRAPHS;NEEDS" ${ARGN})
  if(NOT DFG_BUILD_TESTS)
    return()
  endif()
  if(DFG_NODES)
    foreach(n ${V_NEEDS})
      if(NOT n IN_LIST DFG_NODES)
        return()
      endif()
    endforeach()
  endif()
  foreach(g ${V_GRAPHS})
    add_test(NAME validate_${g} COMMAND $<TARGET_FILE:dfg_cli> validate ${PROJECT_SOURCE_DIR}/graphs/${g}.yaml)
    # Under the sanitize stage LeakSanitizer's tracer crashed (signal 11 in StopTheWorld) at the
    # exit of two such validations in one CI rehearsal, in parallel with the drone tests, and
    # never alone; they run no node code (cli_validate_ok checks the same plugin loading with
    # leak detection on), so leak detection is off for them only.
    set_tests_properties(validate_${g} PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "ok \\("
      ENVIRONMENT "DFG_PLUGIN_PATH=${DFG_PLUGIN_BUILD_DIR};LSAN_OPTIONS=detect_leaks=0")
  endforeach()
endfunction()

set(DFG_NODES "" CACHE STRING "node folders to build (empty: all)")
file(GLOB children CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(DFG_NODES AND NOT child IN_LIST DFG_NODES)
    continue()
  endif()
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()

# The thesis pipeline's graph files (the split deployment, the evaluations and their variants
# beyond the thesis; the main job is validated in nodes/visual_correction) must validate against the nodes as built. The subgraphs of
# graphs/pipeline/ are validated through the graphs that include them (alone, their exported
# inputs are unwired); the real-drone graphs are listed in nodes/ar_drone2 and nodes/tello.
dfg_validate_graphs(
  GRAPHS thesis_altitude collision_avoidance_split thesis thesis_imu eval_response
         eval_response_imu eval_assisted eval_assisted_imu
         thesis_anchored eval_response_anchored eval_assisted_anchored soak eval_localization
  NEEDS bpa controller drone_source five_point flight_log key_image_gate map matcher
        pose_integrator query_server resource_monitor sift triangulator)
dfg_validate_graphs(GRAPHS thesis_flow eval_response_flow eval_assisted_flow
  NEEDS bpa controller drone_source five_point flight_log flow_matcher key_image_gate map
        pose_integrator query_server triangulator)
dfg_validate_graphs(GRAPHS eval_map_quality
  NEEDS bpa controller drone_source five_point flight_log key_image_gate map map_quality matcher
        pose_integrator query_server sift triangulator)
dfg_validate_graphs(GRAPHS vision_euroc
  NEEDS drone_source five_point key_image_gate matcher pose_integrator sift triangulator)
