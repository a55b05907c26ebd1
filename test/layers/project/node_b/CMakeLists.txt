add_library(dfg_b_obj OBJECT ../empty.cpp)
target_link_libraries(dfg_b_obj PUBLIC dfg_framework dfg_shared)
target_include_directories(dfg_b_obj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
