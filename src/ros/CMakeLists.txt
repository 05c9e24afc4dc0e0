# ROS glue (MoveIt's core/ROS split): message conversions and rviz markers. Nodes link this.
add_library(humanoid_mldof_ros conversions.cpp markers.cpp robot_description.cpp)
add_dependencies(humanoid_mldof_ros ${PROJECT_NAME}_generate_messages_cpp)
target_include_directories(humanoid_mldof_ros PUBLIC ${PROJECT_SOURCE_DIR}/include
                           ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_include_directories(humanoid_mldof_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(humanoid_mldof_ros PUBLIC humanoid_mldof_planning humanoid_mldof_walking
                      humanoid_mldof_world ${catkin_LIBRARIES})
target_compile_options(humanoid_mldof_ros PRIVATE ${HUMANOID_MLDOF_WARNINGS})
