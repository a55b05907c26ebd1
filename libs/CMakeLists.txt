# Shared code of the nodes: one static library per folder (libs/<name>/, target dfg_<name>, alias
# dfg::<name>, namespace dfg::<name>, headers include/dfg_<name>/). Every subfolder with a
# CMakeLists.txt is one library; libraries never use nodes.
file(GLOB children CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
