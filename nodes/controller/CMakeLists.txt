# controller: the reactive controllers of thesis 5.2 (autonomous forward flight, assisted
# flight) and look_first (autonomous, looks before it moves), with a fail-safe towards hovering.
find_package(fmt REQUIRED)
dfg_add_node(NAME controller
  SOURCES controller.cpp autonomous_flight.cpp look_first_flight.cpp assisted_flight.cpp map_check.cpp
    baseline_motion.cpp
  LIBS fmt::fmt)
dfg_add_node_test(NAME controller SOURCES test/controller_test.cpp)
dfg_add_node_bench(NAME controller SOURCES bench/controller_bench.cpp)
