# dfg_map_io: the occupancy map's bytes (OctoMap's binary tree, the `data` of dfg.msg.OccupancyMap)
# to and from an octomap::OcTree, with every byte validated before OctoMap reads it.
find_package(octomap REQUIRED)

dfg_add_library(NAME map_io
  SOURCES src/bt_check.cpp src/octree_bytes.cpp
  LIBS ${OCTOMAP_LIBRARIES}
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS})
dfg_add_library_test(NAME map_io TIMEOUT 120
  SOURCES test/bt_check_test.cpp test/octree_bytes_test.cpp)
