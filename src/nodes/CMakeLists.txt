# ROS nodes: thin wrappers around the core libraries (through humanoid_mldof_ros).
foreach(node planner_node walking_node map_publisher)
  add_executable(${node} ${node}.cpp)
  target_link_libraries(${node} humanoid_mldof_ros)
  target_compile_options(${node} PRIVATE ${HUMANOID_MLDOF_WARNINGS})
  install(TARGETS ${node} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
