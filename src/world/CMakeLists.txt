# Core module 'world': scenario files and OctoMap input/output (see include/humanoid_mldof/world/).
humanoid_mldof_core_library(world
  SOURCES scenario.cpp octomap_io.cpp
  LINK humanoid_mldof_common Eigen3::Eigen ${OCTOMAP_LIBRARIES} yaml-cpp)
target_include_directories(humanoid_mldof_world SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
