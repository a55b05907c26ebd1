# Framework tests (unit + whole-graph), CLI tests, and the messaging benchmark.

# Plugins that must fail to load, in a folder of their own (never on the default path).
set(DFG_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
add_library(dfg_bad_abi MODULE plugins/bad_abi.cpp)
add_library(dfg_not_a_plugin MODULE plugins/not_a_plugin.cpp)
set_target_properties(dfg_bad_abi dfg_not_a_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DFG_TEST_PLUGIN_DIR})
file(WRITE ${DFG_TEST_PLUGIN_DIR}/libdfg_garbage.so "this is not an ELF file\n")

add_executable(test_framework
  framework/value_test.cpp
  framework/graph_validation_test.cpp
  framework/executor_test.cpp
  framework/harness_test.cpp
  framework/plugin_test.cpp
  framework/node_env_test.cpp)
target_link_libraries(test_framework PRIVATE dfg::framework dfg::msg GTest::gtest GTest::gtest_main)
target_compile_definitions(test_framework PRIVATE
  DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DFG_TEST_PLUGIN_DIR="${DFG_TEST_PLUGIN_DIR}"
  DFG_TEST_GRAPHS="${CMAKE_CURRENT_SOURCE_DIR}/graphs")
add_dependencies(test_framework dfg_bad_abi dfg_not_a_plugin dfg_demo)
dfg_set_warnings(test_framework)
add_test(NAME test_framework COMMAND test_framework)
set_tests_properties(test_framework PROPERTIES LABELS "unit;framework" TIMEOUT 300)

# The command line, as a user runs it.
set(DFG_BIN $<TARGET_FILE:dfg_cli>)
add_test(NAME cli_nodes_lists_demo COMMAND ${DFG_BIN} nodes counter)
set_tests_properties(cli_nodes_lists_demo PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "outputs:.*out.*dfg.msg.Scalar.*rate_hz")
add_test(NAME cli_version COMMAND ${DFG_BIN} --version)  # the project's version (CMakeLists.txt)
set_tests_properties(cli_version PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "^dfg ${PROJECT_VERSION}\n$")
add_test(NAME cli_validate_ok COMMAND ${DFG_BIN} validate ${PROJECT_SOURCE_DIR}/graphs/examples/demo.yaml)
set_tests_properties(cli_validate_ok PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "ok \\(7 nodes")
add_test(NAME cli_validate_reports_errors COMMAND ${DFG_BIN} validate ${CMAKE_CURRENT_SOURCE_DIR}/graphs/bad_port.yaml)
set_tests_properties(cli_validate_reports_errors PROPERTIES LABELS "cli" WILL_FAIL TRUE)
add_test(NAME cli_validate_error_text COMMAND ${DFG_BIN} validate ${CMAKE_CURRENT_SOURCE_DIR}/graphs/bad_port.yaml)
set_tests_properties(cli_validate_error_text PROPERTIES LABELS "cli"
  PASS_REGULAR_EXPRESSION "bad_port.yaml:9:11: node .counter. \\(counter\\) has no output .missing.; its outputs are: out")
add_test(NAME cli_run_demo COMMAND ${DFG_BIN} run ${PROJECT_SOURCE_DIR}/graphs/examples/demo.yaml --set counter.count=20)
set_tests_properties(cli_run_demo PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "sources finished.*counter +counter +0 +20")
# dfg run --metrics: the JSON has the outcome and the per-input queue figures; a path that cannot
# be written is an error before the run
add_test(NAME cli_run_metrics_json COMMAND bash -c
  "${DFG_BIN} run ${PROJECT_SOURCE_DIR}/graphs/examples/demo.yaml --set counter.count=20 --quiet --metrics ${CMAKE_CURRENT_BINARY_DIR}/metrics.json && grep -q '\"ok\": true' ${CMAKE_CURRENT_BINARY_DIR}/metrics.json && grep -q '\"max_queued\"' ${CMAKE_CURRENT_BINARY_DIR}/metrics.json && grep -q '\"policy\"' ${CMAKE_CURRENT_BINARY_DIR}/metrics.json && echo metrics-ok")
set_tests_properties(cli_run_metrics_json PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "metrics-ok")
add_test(NAME cli_run_metrics_unwritable COMMAND ${DFG_BIN} run ${PROJECT_SOURCE_DIR}/graphs/examples/demo.yaml --metrics /nonexistent-dir/m.json)
set_tests_properties(cli_run_metrics_unwritable PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "cannot write the metrics to '/nonexistent-dir/m.json'")
# --metrics is rewritten atomically during the run: a SIGKILLed run leaves its last complete figures
add_test(NAME cli_run_metrics_killed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/metrics_kill_test.sh ${DFG_BIN} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_metrics_killed PROPERTIES LABELS "cli" TIMEOUT 60)
add_test(NAME cli_graph_dot COMMAND ${DFG_BIN} graph ${PROJECT_SOURCE_DIR}/graphs/examples/demo.yaml --format dot)
set_tests_properties(cli_graph_dot PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "\"counter\" -> \"double\" \\[label=\"out -> in.ndfg.msg.Scalar\"\\]")
# `dfg schema` against the shipped graphs and against bad parameters and inputs (valijson).
find_package(nlohmann_json REQUIRED)
add_executable(test_cli_schema cli/schema_test.cpp)
target_link_libraries(test_cli_schema PRIVATE GTest::gtest GTest::gtest_main yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_schema PRIVATE DFG_BIN="$<TARGET_FILE:dfg_cli>" DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli_schema dfg_cli)
dfg_set_warnings(test_cli_schema)
add_test(NAME test_cli_schema COMMAND test_cli_schema)
set_tests_properties(test_cli_schema PROPERTIES LABELS "cli" TIMEOUT 300)
add_test(NAME cli_sigint_drains COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sigint_test.sh ${DFG_BIN} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_sigint_drains PROPERTIES LABELS "cli" TIMEOUT 60)

# Every tracked C++ file as .clang-format says (100 columns): tools/check_format.sh --fix mends.
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(format PROPERTIES LABELS "lint" PASS_REGULAR_EXPRESSION "format: [0-9]+ files clean")

add_subdirectory(dds)  # the DDS transport's tests and benchmark (skipped without Cyclone DDS)
add_subdirectory(record)  # MCAP record/replay (dfg record, dfg replay, dfg bag)
add_subdirectory(view)  # the live view and view recordings, read by Foxglove's libraries
add_subdirectory(layers)  # the configure-time layer check (cmake/dfg_layers.cmake)

if(DFG_BUILD_BENCHMARKS)
  add_executable(bench_messaging bench/messaging_bench.cpp)
  target_link_libraries(bench_messaging PRIVATE dfg::framework dfg::msg benchmark::benchmark)
  set_target_properties(bench_messaging PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endif()

# The installed package: a node built out of tree with find_package(dfg), run by the installed dfg.
add_test(NAME install_out_of_tree_node COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/run_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install_out_of_tree_node PROPERTIES LABELS "install" TIMEOUT 300)

# Node faults in the real pipeline (docs/reliability.md, "Node faults"): test nodes that throw,
# hang or segfault on purpose, in a folder of their own, spliced into the pipeline's graphs.
set(DFG_FAULT_PLUGIN_DIR ${CMAKE_BINARY_DIR}/fault_plugins)
add_library(dfg_fault_nodes MODULE plugins/fault_nodes.cpp)
target_link_libraries(dfg_fault_nodes PRIVATE dfg::framework dfg::msg)
set_target_properties(dfg_fault_nodes PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DFG_FAULT_PLUGIN_DIR})
dfg_set_warnings(dfg_fault_nodes)
foreach(fault throw hang segfault)
  add_test(NAME node_fault_${fault} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults/node_fault_test.sh
           $<TARGET_FILE:dfg_cli> ${DFG_FAULT_PLUGIN_DIR} ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/node_fault_${fault} ${fault})
  set_tests_properties(node_fault_${fault} PROPERTIES LABELS "faults" TIMEOUT 300
    SKIP_RETURN_CODE 77)
endforeach()
# hang and segfault run on the wall clock (two processes over DDS for segfault): alone; throw
# runs on the deterministic clock, which no load changes
set_tests_properties(node_fault_hang node_fault_segfault PROPERTIES RUN_SERIAL TRUE)
set_tests_properties(node_fault_segfault PROPERTIES LABELS "faults;dds")
