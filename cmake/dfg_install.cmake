# `cmake --install` gives: headers, libdfg, the `dfg` command, the plugins, and a CMake package
# (find_package(dfg) + dfg_add_node()) for writing nodes in a repository of one's own.
include(CMakePackageConfigHelpers)
set_target_properties(dfg_framework PROPERTIES EXPORT_NAME framework)
install(EXPORT dfgTargets NAMESPACE dfg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfg)
configure_package_config_file(cmake/dfgConfig.cmake.in ${CMAKE_BINARY_DIR}/dfgConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfg)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dfgConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dfgConfig.cmake ${CMAKE_BINARY_DIR}/dfgConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfg)
install(FILES schemas/graph.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/dfg/schemas)
# The node functions (dfg_add_node, dfg_add_node_test, dfg_add_node_bench) and the warning set
# they apply, shared with this tree: dfgConfig.cmake includes them.
install(FILES cmake/dfg_node.cmake cmake/dfg_warnings.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfg)
