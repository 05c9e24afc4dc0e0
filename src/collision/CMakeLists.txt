# Core module 'collision': see include/humanoid_mldof/collision/.
humanoid_mldof_core_library(collision
  SOURCES map_snapshot.cpp step_envelope.cpp whole_body_checker.cpp naive_checker.cpp
           motion_kind.cpp sway_margins.cpp
  LINK humanoid_mldof_common humanoid_mldof_model fcl ${OCTOMAP_LIBRARIES} ${orocos_kdl_LIBRARIES} yaml-cpp)
target_include_directories(humanoid_mldof_collision SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
