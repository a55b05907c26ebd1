# libdfg_record: MCAP recording and replay (`dfg record`, `dfg replay`, `dfg bag`). Messages are
# CDR-encoded by the DDS codecs, so it needs the DDS transport library; zstd compresses chunks.
if(NOT TARGET dfg::dds)
  message(STATUS "dfg: no DDS transport, so no MCAP record/replay (dfg_record)")
  return()
endif()
find_library(DFG_ZSTD_LIB zstd)
find_path(DFG_ZSTD_INCLUDE zstd.h)
if(NOT DFG_ZSTD_LIB OR NOT DFG_ZSTD_INCLUDE)
  message(STATUS "dfg: libzstd-dev not found: no MCAP record/replay (dfg_record)")
  return()
endif()

set(DFG_IDL_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_files.hpp)
file(GLOB DFG_RECORD_IDL CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.idl)
add_custom_command(OUTPUT ${DFG_IDL_HEADER}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${PROJECT_SOURCE_DIR}/schemas -DOUT=${DFG_IDL_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl.cmake
  DEPENDS ${DFG_RECORD_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/gen_idl.cmake
  COMMENT "embedding schemas/*.idl for MCAP schemas")

add_library(dfg_record SHARED src/mcap.cpp src/cdr.cpp src/record.cpp ${DFG_IDL_HEADER})
add_library(dfg::record ALIAS dfg_record)
set_target_properties(dfg_record PROPERTIES OUTPUT_NAME dfg_record VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(dfg_record PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dfg_record PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(dfg_record SYSTEM PRIVATE ${DFG_ZSTD_INCLUDE})
target_link_libraries(dfg_record PUBLIC dfg::dds dfg::framework PRIVATE ${DFG_ZSTD_LIB})
dfg_set_warnings(dfg_record)
install(TARGETS dfg_record
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/dfg/record DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dfg)
