add_executable(dfg_cli main.cpp commands.cpp run_command.cpp launch.cpp topic.cpp security.cpp record_commands.cpp
  schema_command.cpp)
set_target_properties(dfg_cli PROPERTIES OUTPUT_NAME dfg RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
find_package(nlohmann_json REQUIRED)
target_link_libraries(dfg_cli PRIVATE dfg::framework nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(dfg_cli PRIVATE CLI11::CLI11)
endif()
# The DDS transport (`dfg run --host`, `dfg topic`), when Cyclone DDS was found.
if(TARGET dfg::dds)
  target_link_libraries(dfg_cli PRIVATE dfg::dds dfg::msg_dds)
  target_compile_definitions(dfg_cli PRIVATE DFG_HAVE_DDS=1)
endif()
dfg_set_warnings(dfg_cli)
install(TARGETS dfg_cli EXPORT dfgTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# MCAP recording and replay (`dfg record`, `dfg replay`, `dfg bag`), when libdfg_record was built.
if(TARGET dfg::record)
  target_link_libraries(dfg_cli PRIVATE dfg::record)
  target_compile_definitions(dfg_cli PRIVATE DFG_HAVE_RECORD=1)
endif()
# The live view (`dfg run --view`, `--record F --profile view`), when libs/view was built.
if(TARGET dfg::view)
  target_link_libraries(dfg_cli PRIVATE dfg::view)
  target_compile_definitions(dfg_cli PRIVATE DFG_HAVE_VIEW=1)
endif()
