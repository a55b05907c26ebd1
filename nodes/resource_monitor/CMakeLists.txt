# resource_monitor: samples this process's memory, file descriptors and threads (soak tests).
dfg_add_node(NAME resource_monitor SOURCES resource_monitor.cpp process_stats.cpp)
dfg_add_node_test(NAME resource_monitor SOURCES test/resource_monitor_test.cpp)
