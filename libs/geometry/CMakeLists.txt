# dfg_geometry: the small fixed-size vector, matrix, rigid-transform and quaternion types the
# simulator and the dataset readers compute in (header-only vectors; quaternions in src/).
dfg_add_library(NAME geometry SOURCES src/quat.cpp)
dfg_add_library_test(NAME geometry SOURCES test/geometry_test.cpp)
