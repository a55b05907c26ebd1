if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dfg/CMakeLists.txt)
  add_subdirectory(dfg)
endif()
