# Demo nodes: small examples of writing nodes (a source, a transform, a sink, a slow stage, a
# stamp-synchronized join, a service and its client). The framework's own tests use them.
dfg_add_node(NAME demo SOURCES counter.cpp scale.cpp printer.cpp slow.cpp adder.cpp
                               accumulator.cpp monitor.cpp plugin.cpp)
dfg_add_node_test(NAME demo SOURCES test/demo_nodes_test.cpp)
