# pose_integrator: IMU messages to camera poses in W (thesis 3.2).
find_package(Eigen3 REQUIRED NO_MODULE)

dfg_add_node(NAME pose_integrator
  SOURCES pose_integrator.cpp navdata_integrator.cpp strapdown_integrator.cpp altitude_filter.cpp
  LIBS Eigen3::Eigen)

# Synthetic motions with exact poses, the first seconds of the EuRoC flight, and the whole
# 145 s EuRoC IMU log against ground truth (all of it runs in under a second, so no "slow" label).
dfg_add_node_test(NAME pose_integrator
  SOURCES test/pose_integrator_test.cpp test/altitude_test.cpp test/euroc_full_test.cpp
          test/euroc_eval.cpp
  LIBS dfg::datasets)

# The evaluation printed as the README's tables.
add_executable(pose_integrator_euroc_eval tools/euroc_eval_main.cpp test/euroc_eval.cpp)
target_link_libraries(pose_integrator_euroc_eval PRIVATE dfg_pose_integrator_obj dfg::framework
                                                        dfg::datasets)
target_compile_definitions(pose_integrator_euroc_eval PRIVATE DFG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(pose_integrator_euroc_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
dfg_set_warnings(pose_integrator_euroc_eval)

dfg_add_node_bench(NAME pose_integrator SOURCES bench/pose_integrator_bench.cpp)
