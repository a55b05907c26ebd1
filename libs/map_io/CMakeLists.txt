# dfg_map_io: the occupancy map's bytes (OctoMap's binary tree, the `data` of dfg.msg.OccupancyMap)
# to and from an octomap::OcTree, with every byte validated before OctoMap reads it.
find_package(octomap REQUIRED)

add_library(dfg_map_io STATIC src/bt_check.cpp src/octree_bytes.cpp)
add_library(dfg::map_io ALIAS dfg_map_io)
target_include_directories(dfg_map_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(dfg_map_io SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(dfg_map_io PUBLIC ${OCTOMAP_LIBRARIES})
dfg_set_warnings(dfg_map_io)

if(DFG_BUILD_TESTS)
  add_executable(test_lib_map_io test/bt_check_test.cpp test/octree_bytes_test.cpp)
  target_link_libraries(test_lib_map_io PRIVATE dfg_map_io GTest::gtest GTest::gtest_main)
  dfg_set_warnings(test_lib_map_io)
  add_test(NAME test_lib_map_io COMMAND test_lib_map_io)
  set_tests_properties(test_lib_map_io PROPERTIES LABELS "unit;libs" TIMEOUT 120)
endif()
