# Core module 'benchmark': see include/humanoid_mldof/benchmark/.
# OMPL's peers (ompl_peers.cpp), the walk judge (walk_judge.cpp) and the ompl::tools::Benchmark
# harness behind `bench`.
humanoid_mldof_core_library(benchmark
  SOURCES ompl_peers.cpp qrrt_peer.cpp walk_judge.cpp bench.cpp dof_scaling.cpp
  LINK humanoid_mldof_planning humanoid_mldof_walking humanoid_mldof_collision
       humanoid_mldof_world humanoid_mldof_model humanoid_mldof_viz ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json
       yaml-cpp)
target_include_directories(humanoid_mldof_benchmark SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
