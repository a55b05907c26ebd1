# A node written outside the dfg repository, against the installed package.
cmake_minimum_required(VERSION 3.22)
project(my_offset_node CXX)
find_package(dfg REQUIRED)
dfg_add_node(NAME offset SOURCES offset.cpp)
