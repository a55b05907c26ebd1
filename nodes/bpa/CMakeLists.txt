# bpa: ball-pivoting densification (thesis 4.2.3). CGAL is used by ball_pivoting_mesher.cpp only.
find_package(CGAL REQUIRED)
dfg_add_node(NAME bpa
  SOURCES bpa.cpp ball_pivoting_mesher.cpp surface_sampler.cpp ply_writer.cpp
  LIBS CGAL::CGAL)
dfg_add_node_test(NAME bpa SOURCES test/bpa_test.cpp)
dfg_add_node_bench(NAME bpa SOURCES bench/bpa_bench.cpp)
