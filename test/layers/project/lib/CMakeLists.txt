add_library(dfg_shared STATIC ../empty.cpp)
target_link_libraries(dfg_shared PUBLIC dfg_framework)
