# tello: DJI/Ryze Tello SDK 2.0 over UDP (command/rc on 8889, state on 8890, H.264 video on 11111).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
dfg_add_node(NAME tello SOURCES tello.cpp tello_protocol.cpp tello_video.cpp
             LIBS dfg_drivers opencv_imgproc)
dfg_add_node_test(NAME tello SOURCES test/tello_test.cpp test/tello_video_test.cpp LIBS opencv_imgproc
                  TIMEOUT 120)
# The Tello graphs validate against the node contracts where every node they use is built (all
# nodes, or a DFG_NODES list that holds them; folders are configured in name order, so a TARGET
# check here would not see the later ones).
set(_graph_nodes teleop pose_integrator key_image_gate sift matcher five_point triangulator bpa
  map query_server controller)
set(_all_built TRUE)
if(DFG_NODES)
  foreach(n ${_graph_nodes})
    if(NOT n IN_LIST DFG_NODES)
      set(_all_built FALSE)
    endif()
  endforeach()
endif()
if(DFG_BUILD_TESTS AND _all_built)
  foreach(g tello_assisted tello_teleop)
    add_test(NAME validate_${g} COMMAND $<TARGET_FILE:dfg_cli> validate ${PROJECT_SOURCE_DIR}/graphs/${g}.yaml)
    # Under the sanitize stage LeakSanitizer's tracer crashed (signal 11 in StopTheWorld) at the
    # exit of these validations twice in one CI rehearsal, in parallel with the drone tests, and
    # never alone; they run no node code (cli_validate_ok checks the same plugin loading with
    # leak detection on), so leak detection is off for them only.
    set_tests_properties(validate_${g} PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "ok \\("
      ENVIRONMENT "DFG_PLUGIN_PATH=${DFG_PLUGIN_BUILD_DIR};LSAN_OPTIONS=detect_leaks=0")
  endforeach()
endif()
