# The functions that build node plugins, their tests and benchmarks. The same file serves dfg's
# own tree (included by the top CMakeLists.txt) and the installed package (included by
# dfgConfig.cmake after find_package(dfg)), so a node folder builds alike in and out of tree.
#
# Variables it reads (all have defaults for the package):
#   DFG_PLUGIN_BUILD_DIR   where plugins are placed in the build tree (default <build>/plugins)
#   DFG_NODE_INSTALL_DIR   where `cmake --install` puts them (package: the installed dfg's own
#                          plugin folder, which it searches; in tree: lib/dfg/plugins)
#   DFG_BUILD_TESTS, DFG_BUILD_BENCHMARKS   OFF skips dfg_add_node_test / dfg_add_node_bench
#                          (unset: built)
if(NOT DEFINED DFG_PLUGIN_BUILD_DIR)
  set(DFG_PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugins")
endif()
if(NOT DEFINED DFG_NODE_INSTALL_DIR)
  set(DFG_NODE_INSTALL_DIR "${DFG_PLUGIN_INSTALL_DIR}")
endif()
# dfg's own tests share helpers in test/support (datasets, fixtures); a package user has none.
get_filename_component(_dfg_test_support "${CMAKE_CURRENT_LIST_DIR}/../test/support" ABSOLUTE)
if(EXISTS "${_dfg_test_support}")
  set(DFG_TEST_SUPPORT_DIR "${_dfg_test_support}")
endif()

# dfg_add_node(NAME <name> SOURCES <files...> [LIBS <targets...>] [INCLUDES <dirs...>]
#              [SYSTEM_INCLUDES <dirs...>])
#
# Builds the node folder's sources once (an OBJECT library dfg_<name>_obj) and links them into
#   - the plugin libdfg_<name>.so, placed in DFG_PLUGIN_BUILD_DIR and installed into
#     DFG_NODE_INSTALL_DIR, and
#   - any test made with dfg_add_node_test(), so tests can reach internal functions too.
# The node folder itself is on the include path; INCLUDES and SYSTEM_INCLUDES add more (SYSTEM:
# third-party headers, no warnings from them).
function(dfg_add_node)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;INCLUDES;SYSTEM_INCLUDES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "dfg_add_node: NAME and SOURCES are required")
  endif()
  set(obj dfg_${ARG_NAME}_obj)
  add_library(${obj} OBJECT ${ARG_SOURCES})
  # The objects go into a shared library (the plugin): position-independent, whatever the
  # project's default.
  set_target_properties(${obj} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${obj} PUBLIC cxx_std_17)
  target_link_libraries(${obj} PUBLIC dfg::framework dfg::msg ${ARG_LIBS})
  target_include_directories(${obj} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${obj} SYSTEM PUBLIC ${ARG_SYSTEM_INCLUDES})
  endif()
  dfg_set_warnings(${obj})
  add_library(dfg_${ARG_NAME} MODULE $<TARGET_OBJECTS:${obj}>)
  target_link_libraries(dfg_${ARG_NAME} PRIVATE ${obj})
  set_target_properties(dfg_${ARG_NAME} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY "${DFG_PLUGIN_BUILD_DIR}"
    OUTPUT_NAME dfg_${ARG_NAME}
    INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS dfg_${ARG_NAME} LIBRARY DESTINATION ${DFG_NODE_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY DFG_PLUGINS dfg_${ARG_NAME})
endfunction()

# dfg_add_node_test(NAME <node> SOURCES <files...> [LIBS ...] [LABELS ...] [TIMEOUT s])
# A GoogleTest executable test_<node>, linked with the node's objects (dfg_add_node first) and
# the framework (dfg/testing.hpp), registered with add_test (call enable_testing() before);
# ctest runs it with DFG_PLUGIN_PATH set to the build tree's plugin folder.
function(dfg_add_node_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(DEFINED DFG_BUILD_TESTS AND NOT DFG_BUILD_TESTS)
    return()
  endif()
  if(NOT TARGET dfg_${ARG_NAME}_obj)
    message(FATAL_ERROR "dfg_add_node_test(NAME ${ARG_NAME}): no node '${ARG_NAME}' "
                        "(call dfg_add_node(NAME ${ARG_NAME} ...) first)")
  endif()
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest REQUIRED)
  endif()
  set(exe test_${ARG_NAME})
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE dfg_${ARG_NAME}_obj dfg::framework GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(DFG_TEST_SUPPORT_DIR)
    target_include_directories(${exe} PRIVATE ${DFG_TEST_SUPPORT_DIR})  # shared test helpers
  endif()
  dfg_set_warnings(${exe})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${exe} COMMAND ${exe})
  set_tests_properties(${exe} PROPERTIES LABELS "unit;node;${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "DFG_SOURCE_DIR=${PROJECT_SOURCE_DIR};DFG_PLUGIN_PATH=${DFG_PLUGIN_BUILD_DIR}")
endfunction()

# dfg_add_node_bench(NAME <node> SOURCES <files...> [LIBS ...]): a Google Benchmark binary,
# built by default and never run by ctest (timings on shared machines belong in benchmarks).
function(dfg_add_node_bench)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(DEFINED DFG_BUILD_BENCHMARKS AND NOT DFG_BUILD_BENCHMARKS)
    return()
  endif()
  if(NOT TARGET benchmark::benchmark)
    find_package(benchmark REQUIRED)
  endif()
  set(exe bench_${ARG_NAME})
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE dfg_${ARG_NAME}_obj dfg::framework benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(DFG_TEST_SUPPORT_DIR)
    target_include_directories(${exe} PRIVATE ${DFG_TEST_SUPPORT_DIR})
  endif()
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()
