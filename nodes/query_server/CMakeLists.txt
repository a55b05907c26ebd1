# query_server: the collision-check service of thesis 5.1 on a copy of the occupancy map.
find_package(octomap REQUIRED)
dfg_add_node(NAME query_server
  SOURCES query_server.cpp check_rectangle.cpp ray_caster.cpp corridor.cpp
  LIBS dfg::map_io ${OCTOMAP_LIBRARIES}
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS})
dfg_add_node_test(NAME query_server SOURCES test/query_server_test.cpp test/corridor_test.cpp)
dfg_add_node_bench(NAME query_server SOURCES bench/query_server_bench.cpp)
