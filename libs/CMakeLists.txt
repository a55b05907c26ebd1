# Shared code between the framework and the nodes: one static library per folder
# (libs/<name>/: include/dfg_<name>/, src/, test/; target dfg_<name>, alias dfg::<name>, namespace
# dfg::<name>). A library may use the framework and other libraries, never a node
# (cmake/dfg_layers.cmake checks this at configure time).
file(GLOB children CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
