# Core module 'planning': see include/humanoid_mldof/planning/.
# orocos-kdl is linked BEFORE OMPL on purpose: libompl exports its own instantiations of Eigen
# templates (JacobiSVD & co.) that would otherwise interpose KDL's in any executable linking
# both, and KDL's ChainIkSolverPos_LMA (used by the collision step envelope) then aborts on an
# Eigen assertion. Load order decides which definition wins, and --as-needed would drop KDL from
# this library's NEEDED list (it uses no KDL symbol itself), hence --no-as-needed around it.
humanoid_mldof_core_library(planning
  SOURCES planner_config.cpp state_space.cpp multilevel_rrt.cpp plan.cpp
  LINK humanoid_mldof_collision humanoid_mldof_world humanoid_mldof_model
       -Wl,--no-as-needed ${orocos_kdl_LIBRARIES} -Wl,--as-needed ${OMPL_LIBRARIES} yaml-cpp)
target_include_directories(humanoid_mldof_planning SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
