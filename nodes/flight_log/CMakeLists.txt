dfg_add_node(NAME flight_log SOURCES flight_log.cpp)
dfg_add_node_test(NAME flight_log SOURCES test/flight_log_test.cpp)
