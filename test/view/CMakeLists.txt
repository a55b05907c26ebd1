# The live view and view recordings against Foxglove's own JavaScript libraries (npm).
if(NOT TARGET dfg::view)
  return()
endif()
add_test(NAME view_interop_foxglove
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_interop_test.sh $<TARGET_FILE:dfg_cli>
                 ${PROJECT_SOURCE_DIR}/graphs/thesis_altitude.yaml ${CMAKE_CURRENT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/view_interop ${PROJECT_SOURCE_DIR}/graphs/collision_avoidance.yaml)
set_tests_properties(view_interop_foxglove PROPERTIES LABELS "view;cli" TIMEOUT 400 SKIP_RETURN_CODE 77)
