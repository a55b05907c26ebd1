add_executable(dfg_cli main.cpp commands.cpp)
set_target_properties(dfg_cli PROPERTIES OUTPUT_NAME dfg RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(dfg_cli PRIVATE dfg::framework)
if(TARGET CLI11::CLI11)
  target_link_libraries(dfg_cli PRIVATE CLI11::CLI11)
endif()
dfg_set_warnings(dfg_cli)
install(TARGETS dfg_cli EXPORT dfgTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
