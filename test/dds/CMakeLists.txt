# DDS transport tests (label "dds"); the network-namespace test is labelled "netns" as well.
if(NOT TARGET dfg::dds)
  message(STATUS "dfg: no DDS transport, test/dds skipped")
  return()
endif()

# Test nodes (every message type), in a folder of their own: tests add it with DFG_PLUGIN_PATH.
set(DFG_DDS_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_dds_plugins)
add_library(dfg_ddstest MODULE plugin/all_types.cpp)
target_link_libraries(dfg_ddstest PRIVATE dfg::framework dfg::msg)
set_target_properties(dfg_ddstest PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DFG_DDS_TEST_PLUGIN_DIR})
dfg_set_warnings(dfg_ddstest)

set(DFG_DDS_TEST_ENV "DFG_PLUGIN_PATH=${DFG_DDS_TEST_PLUGIN_DIR}:${DFG_PLUGIN_BUILD_DIR}")

add_executable(test_dds_codec codec_test.cpp)
target_link_libraries(test_dds_codec PRIVATE dfg::dds dfg::msg_dds GTest::gtest GTest::gtest_main)
dfg_set_warnings(test_dds_codec)
add_test(NAME test_dds_codec COMMAND test_dds_codec)
set_tests_properties(test_dds_codec PROPERTIES LABELS "dds;unit" TIMEOUT 120)

add_executable(test_dds_transport transport_test.cpp)
target_link_libraries(test_dds_transport PRIVATE dfg::dds dfg::msg_dds GTest::gtest GTest::gtest_main)
target_compile_definitions(test_dds_transport PRIVATE
  DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DFG_BIN="$<TARGET_FILE:dfg_cli>"
  DFG_DDS_TEST_PLUGIN_DIR="${DFG_DDS_TEST_PLUGIN_DIR}")
add_dependencies(test_dds_transport dfg_cli dfg_ddstest dfg_demo)
dfg_set_warnings(test_dds_transport)
add_test(NAME test_dds_transport COMMAND test_dds_transport)
set_tests_properties(test_dds_transport PROPERTIES LABELS "dds" TIMEOUT 240 ENVIRONMENT "${DFG_DDS_TEST_ENV}")

# DDS Security of the drone link (certificates made by tools/dds_security/make_security.sh;
# skipped with the reason without openssl or the plugins) and isolation by domain and partition.
add_executable(test_dds_security security_test.cpp)
target_link_libraries(test_dds_security PRIVATE dfg::dds dfg::msg_dds GTest::gtest GTest::gtest_main)
target_compile_definitions(test_dds_security PRIVATE
  DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DFG_BIN="$<TARGET_FILE:dfg_cli>"
  DFG_DDS_TEST_PLUGIN_DIR="${DFG_DDS_TEST_PLUGIN_DIR}")
add_dependencies(test_dds_security dfg_cli dfg_ddstest dfg_demo)
dfg_set_warnings(test_dds_security)
add_test(NAME test_dds_security COMMAND test_dds_security)
set_tests_properties(test_dds_security PROPERTIES LABELS "dds" TIMEOUT 240 ENVIRONMENT "${DFG_DDS_TEST_ENV}")

# Two hosts in two network namespaces joined by a veth pair (root and CAP_NET_ADMIN needed;
# skipped with a message otherwise).
add_test(NAME dds_netns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh $<TARGET_FILE:dfg_cli> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(dds_netns PROPERTIES LABELS "dds;netns" TIMEOUT 240 SKIP_RETURN_CODE 77 ENVIRONMENT "${DFG_DDS_TEST_ENV}")

# The command line: launch, topic list/echo/hz.
add_test(NAME dds_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:dfg_cli> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(dds_cli PROPERTIES LABELS "dds;cli" TIMEOUT 120 ENVIRONMENT "${DFG_DDS_TEST_ENV}")

# Inspection of host-local outputs (--expose, expose:); a host loads its own nodes' plugins only.
add_test(NAME dds_expose COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expose_test.sh $<TARGET_FILE:dfg_cli>)
set_tests_properties(dds_expose PROPERTIES LABELS "dds;cli" TIMEOUT 120 ENVIRONMENT "${DFG_DDS_TEST_ENV}")
add_test(NAME dds_host_plugins COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_plugins_test.sh $<TARGET_FILE:dfg_cli>
         $<TARGET_FILE:dfg_demo>)
set_tests_properties(dds_host_plugins PROPERTIES LABELS "dds;cli" TIMEOUT 120 ENVIRONMENT "${DFG_DDS_TEST_ENV}")

if(DFG_BUILD_BENCHMARKS)
  add_executable(bench_dds bench/dds_bench.cpp)
  target_link_libraries(bench_dds PRIVATE dfg::dds dfg::msg_dds benchmark::benchmark)
  set_target_properties(bench_dds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
  # The secure cases make their certificates with tools/dds_security/make_security.sh for a
  # graph of the test and demo nodes.
  target_compile_definitions(bench_dds PRIVATE
    DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DFG_BIN="$<TARGET_FILE:dfg_cli>"
    DFG_DDS_TEST_PLUGIN_DIR="${DFG_DDS_TEST_PLUGIN_DIR}"
    DFG_PLUGIN_BUILD_DIR="${DFG_PLUGIN_BUILD_DIR}")
  add_dependencies(bench_dds dfg_cli dfg_ddstest dfg_demo)
  dfg_set_warnings(bench_dds)
endif()

# The split pipeline (needs every node): in-process vs launched under the deterministic clock
# (identical recordings), and the loss of the ground station mid-flight (controller hover).
add_test(NAME dds_split_deterministic COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_deterministic_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/collision_avoidance_split.yaml ${CMAKE_CURRENT_BINARY_DIR}/split_deterministic)
# The deterministic-clock tests give the same recordings however loaded the machine is: they run
# beside other tests, on a DDS domain of their own; the wall-clock ones (ground lost) run alone.
set_tests_properties(dds_split_deterministic PROPERTIES LABELS "dds" TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT DFG_DDS_DOMAIN=190)
add_test(NAME dds_split_ground_lost COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_fault_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/collision_avoidance_split.yaml ${CMAKE_CURRENT_BINARY_DIR}/split_fault)
set_tests_properties(dds_split_ground_lost PROPERTIES LABELS "dds" TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The same for the main job's pipeline split (every frame over DDS to the ground's depth filter).
add_test(NAME dds_split_dense_deterministic COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_deterministic_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/dense_vision_split.yaml ${CMAKE_CURRENT_BINARY_DIR}/split_dense_deterministic
         "vision/frame controller/cmd" "depth/cloud map/map" 8)
set_tests_properties(dds_split_dense_deterministic PROPERTIES LABELS "dds" TIMEOUT 300
  SKIP_RETURN_CODE 77 ENVIRONMENT DFG_DDS_DOMAIN=191)
add_test(NAME dds_split_dense_ground_lost COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_fault_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/dense_vision_split.yaml ${CMAKE_CURRENT_BINARY_DIR}/split_dense_fault depth)
set_tests_properties(dds_split_dense_ground_lost PROPERTIES LABELS "dds" TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
