# dfg_add_node(NAME <name> SOURCES <files...> [LIBS <targets...>] [INCLUDES <dirs...>])
#
# Builds the node folder's sources once (an OBJECT library) and links them into
#   - the plugin libdfg_<name>.so, placed in the build tree's plugin folder, and
#   - any test made with dfg_add_node_test(), so tests can reach internal functions too.
function(dfg_add_node)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;INCLUDES;SYSTEM_INCLUDES" ${ARGN})
  set(obj dfg_${ARG_NAME}_obj)
  add_library(${obj} OBJECT ${ARG_SOURCES})
  target_link_libraries(${obj} PUBLIC dfg::framework ${ARG_LIBS})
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
  install(TARGETS dfg_${ARG_NAME} LIBRARY DESTINATION ${DFG_PLUGIN_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY DFG_PLUGINS dfg_${ARG_NAME})
endfunction()

# dfg_add_node_test(NAME <node> SOURCES <files...> [LIBS ...] [LABELS ...] [TIMEOUT s])
# A GoogleTest executable linked with the node's objects and the test harness.
function(dfg_add_node_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT DFG_BUILD_TESTS)
    return()
  endif()
  set(exe test_${ARG_NAME})
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE dfg_${ARG_NAME}_obj dfg::framework GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/test/support)  # shared test helpers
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
  if(NOT DFG_BUILD_BENCHMARKS)
    return()
  endif()
  set(exe bench_${ARG_NAME})
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE dfg_${ARG_NAME}_obj dfg::framework benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()
