# Core module 'benchmark': see include/humanoid_mldof/benchmark/.
# OMPL's peers (ompl_peers.cpp) and the ompl::tools::Benchmark harness behind `bench`.
# orocos-kdl before OMPL, as in src/planning/CMakeLists.txt: libompl's Eigen instantiations must
# not interpose KDL's (the collision step envelope's LMA solver aborts on them).
humanoid_mldof_core_library(benchmark
  SOURCES ompl_peers.cpp bench.cpp
  LINK humanoid_mldof_planning humanoid_mldof_collision humanoid_mldof_world humanoid_mldof_model
       humanoid_mldof_viz -Wl,--no-as-needed ${orocos_kdl_LIBRARIES} -Wl,--as-needed
       ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(humanoid_mldof_benchmark SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
