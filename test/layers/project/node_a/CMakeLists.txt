add_library(dfg_a_obj OBJECT ../empty.cpp)
target_link_libraries(dfg_a_obj PUBLIC dfg_framework dfg_shared)
target_include_directories(dfg_a_obj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
