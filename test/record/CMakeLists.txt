# MCAP record/replay tests (label "record"): skipped when libdfg_record was not built.
if(NOT TARGET dfg::record)
  return()
endif()
add_executable(test_record mcap_test.cpp)
target_link_libraries(test_record PRIVATE dfg::record dfg::msg_dds GTest::gtest GTest::gtest_main)
dfg_set_warnings(test_record)
add_test(NAME test_record COMMAND test_record)
set_tests_properties(test_record PROPERTIES LABELS "unit;record" TIMEOUT 120)

add_test(NAME record_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/roundtrip_test.sh $<TARGET_FILE:dfg_cli>
         ${CMAKE_CURRENT_BINARY_DIR}/roundtrip)
set_tests_properties(record_roundtrip PROPERTIES LABELS "record;cli" TIMEOUT 180)
# The thesis pipeline (every stage of the two-view chain has an output to compare) recorded and
# replayed (about 30 s); skipped when its nodes are not built.
add_test(NAME record_flight_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flight_roundtrip_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/thesis_altitude.yaml ${CMAKE_CURRENT_BINARY_DIR}/flight_roundtrip)
set_tests_properties(record_flight_roundtrip PROPERTIES LABELS "record;cli" TIMEOUT 300 SKIP_RETURN_CODE 77)
# A split graph recorded on both hosts (dfg launch --record); the drone's file replayed on the
# ground reproduces the ground's outputs (about 25 s, two processes over DDS on loopback).
add_test(NAME record_split_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_roundtrip_test.sh $<TARGET_FILE:dfg_cli>
         ${PROJECT_SOURCE_DIR}/graphs/collision_avoidance_split.yaml ${CMAKE_CURRENT_BINARY_DIR}/split_roundtrip)
set_tests_properties(record_split_roundtrip PROPERTIES LABELS "record;dds" TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

add_executable(record_sample_writer sample_writer.cpp)
target_link_libraries(record_sample_writer PRIVATE dfg::record dfg::msg_dds)
dfg_set_warnings(record_sample_writer)
add_test(NAME record_interop_foxglove COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.sh
         $<TARGET_FILE:record_sample_writer> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/record_interop)
set_tests_properties(record_interop_foxglove PROPERTIES LABELS "record" TIMEOUT 400 SKIP_RETURN_CODE 77)

if(DFG_BUILD_BENCHMARKS)
  add_executable(bench_record record_bench.cpp)
  target_link_libraries(bench_record PRIVATE dfg::record dfg::msg_dds benchmark::benchmark)
  set_target_properties(bench_record PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
  dfg_set_warnings(bench_record)
endif()

# The Python reader (tools/eval/omgidl.py, mcap_lite.py) against the C++ codecs: every message
# type written as `dfg record` writes it, read back by the IDL alone (every byte accounted for,
# re-encoded byte for byte), and the values of the sample writer's messages.
add_executable(record_every_type_writer every_type_writer.cpp)
target_link_libraries(record_every_type_writer PRIVATE dfg::record dfg::msg_dds)
dfg_set_warnings(record_every_type_writer)
add_test(NAME record_python_idl COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_idl_test.py
         $<TARGET_FILE:record_every_type_writer> $<TARGET_FILE:record_sample_writer>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_idl)
set_tests_properties(record_python_idl PROPERTIES LABELS "record;unit" TIMEOUT 120)
