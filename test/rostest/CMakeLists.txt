# rostests of the ROS interfaces. Each test node is a gtest that rostest launches.
find_package(rostest REQUIRED)

add_rostest_gtest(test_tf_soles tf_soles.test tf_soles_tester.cpp)
target_link_libraries(test_tf_soles humanoid_mldof_model ${catkin_LIBRARIES})
target_include_directories(test_tf_soles SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(test_tf_soles PRIVATE ${HUMANOID_MLDOF_WARNINGS})

add_rostest_gtest(test_pipeline pipeline.test pipeline_tester.cpp)
add_dependencies(test_pipeline planner_node walking_node)
target_link_libraries(test_pipeline humanoid_mldof_ros ${catkin_LIBRARIES})
target_compile_options(test_pipeline PRIVATE ${HUMANOID_MLDOF_WARNINGS})

add_rostest_gtest(test_nodes nodes.test nodes_tester.cpp)
add_dependencies(test_nodes planner_node walking_node)
target_link_libraries(test_nodes humanoid_mldof_ros ${catkin_LIBRARIES})
target_compile_options(test_nodes PRIVATE ${HUMANOID_MLDOF_WARNINGS})

add_rostest_gtest(test_rviz rviz.test rviz_tester.cpp)
target_link_libraries(test_rviz ${catkin_LIBRARIES})
target_include_directories(test_rviz SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(test_rviz PRIVATE ${HUMANOID_MLDOF_WARNINGS})
