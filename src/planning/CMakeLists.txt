# Core module 'planning': see include/humanoid_mldof/planning/.
humanoid_mldof_core_library(planning
  SOURCES planner_config.cpp state_space.cpp search_tree.cpp multilevel_planner.cpp
          multilevel_rrt.cpp multilevel_rrt_connect.cpp planner_factory.cpp short_walk.cpp
          plan.cpp plan_json.cpp level_set.cpp waist_ramp.cpp crouch_depth.cpp
          turn_blend.cpp goal_approach.cpp path_skeleton.cpp walk_memo.cpp
  LINK humanoid_mldof_common humanoid_mldof_collision humanoid_mldof_world humanoid_mldof_model
       ${OMPL_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(humanoid_mldof_planning SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
