# A node written outside the dfg repository, against the installed package: the plugin, a
# header folder of its own (INCLUDES) and a unit test (dfg_add_node_test).
cmake_minimum_required(VERSION 3.22)
project(my_offset_node CXX)
find_package(dfg REQUIRED)
enable_testing()
dfg_add_node(NAME offset SOURCES offset.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)
dfg_add_node_test(NAME offset SOURCES test/offset_test.cpp)
