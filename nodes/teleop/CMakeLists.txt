# teleop: operator velocity commands from the keyboard (terminal) or a Linux joystick.
dfg_add_node(NAME teleop SOURCES teleop.cpp operator_input.cpp)
dfg_add_node_test(NAME teleop SOURCES test/teleop_test.cpp TIMEOUT 60)
