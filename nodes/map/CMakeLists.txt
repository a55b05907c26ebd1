# map: the OctoMap occupancy map of thesis 5.1.
find_package(octomap REQUIRED)
dfg_add_node(NAME map
  SOURCES map.cpp local_octree.cpp
  LIBS dfg::map_io ${OCTOMAP_LIBRARIES}
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS})
dfg_add_node_test(NAME map SOURCES test/map_test.cpp)
dfg_add_node_bench(NAME map SOURCES bench/map_bench.cpp)
