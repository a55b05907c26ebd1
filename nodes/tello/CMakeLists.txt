# tello: DJI/Ryze Tello SDK 2.0 over UDP (command/rc on 8889, state on 8890); video pending.
dfg_add_node(NAME tello SOURCES tello.cpp tello_protocol.cpp udp_socket.cpp)
dfg_add_node_test(NAME tello SOURCES test/tello_test.cpp TIMEOUT 60)
