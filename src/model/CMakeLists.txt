humanoid_mldof_core_library(model
  SOURCES robot_model.cpp leg_ik.cpp standing_balance.cpp
  LINK Eigen3::Eigen ${orocos_kdl_LIBRARIES} ${kdl_parser_LIBRARIES} ${urdfdom_LIBRARIES})
target_include_directories(humanoid_mldof_model SYSTEM PUBLIC
  ${orocos_kdl_INCLUDE_DIRS} ${kdl_parser_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
