# Unit tests exercise the core libraries directly; rostests cover the ROS interfaces.
# humanoid_mldof_gtest(NAME FILE LINK libs...)
function(humanoid_mldof_gtest name file)
  cmake_parse_arguments(ARG "" "" "LINK" ${ARGN})
  # No TIMEOUT argument: catkin_add_gtest ignores it (with a warning).
  catkin_add_gtest(${name} ${file} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # catkin links gtest itself; the tests use gtest's main.
  target_link_libraries(${name} ${ARG_LINK} ${GTEST_MAIN_LIBRARIES})
  target_compile_options(${name} PRIVATE ${HUMANOID_MLDOF_WARNINGS})
endfunction()

humanoid_mldof_gtest(test_common common/test_common.cpp LINK humanoid_mldof_common)
humanoid_mldof_gtest(test_statistics common/test_statistics.cpp LINK humanoid_mldof_common)
humanoid_mldof_gtest(test_robot_model model/test_robot_model.cpp LINK humanoid_mldof_model)
humanoid_mldof_gtest(test_world world/test_world.cpp LINK humanoid_mldof_world)
humanoid_mldof_gtest(test_collision collision/test_collision.cpp LINK humanoid_mldof_collision humanoid_mldof_world)
humanoid_mldof_gtest(test_large_map collision/test_large_map.cpp LINK humanoid_mldof_planning humanoid_mldof_world)
humanoid_mldof_gtest(test_floor collision/test_floor.cpp LINK humanoid_mldof_planning humanoid_mldof_world)
humanoid_mldof_gtest(test_step_envelope collision/test_step_envelope.cpp LINK humanoid_mldof_collision humanoid_mldof_walking)
humanoid_mldof_gtest(test_planning planning/test_planning.cpp LINK humanoid_mldof_planning)
humanoid_mldof_gtest(test_plan_json planning/test_plan_json.cpp LINK humanoid_mldof_planning)
humanoid_mldof_gtest(test_upper_body planning/test_upper_body.cpp LINK humanoid_mldof_planning)
humanoid_mldof_gtest(test_short_walk planning/test_short_walk.cpp LINK humanoid_mldof_planning humanoid_mldof_walking)
humanoid_mldof_gtest(test_crouch_depth planning/test_crouch_depth.cpp LINK humanoid_mldof_planning humanoid_mldof_walking)
humanoid_mldof_gtest(test_path_skeleton planning/test_path_skeleton.cpp LINK humanoid_mldof_planning humanoid_mldof_walking)
humanoid_mldof_gtest(test_footsteps walking/test_footsteps.cpp LINK humanoid_mldof_walking)
humanoid_mldof_gtest(test_sway walking/test_sway.cpp LINK humanoid_mldof_walking)
humanoid_mldof_gtest(test_openings collision/test_openings.cpp LINK humanoid_mldof_collision humanoid_mldof_world)
humanoid_mldof_gtest(test_leg_ik model/test_leg_ik.cpp LINK humanoid_mldof_model)
humanoid_mldof_gtest(test_pattern_generator walking/test_pattern_generator.cpp LINK humanoid_mldof_walking humanoid_mldof_world)
humanoid_mldof_gtest(test_preview_control walking/test_preview_control.cpp LINK humanoid_mldof_walking)
humanoid_mldof_gtest(test_walk_splice walking/test_walk_splice.cpp LINK humanoid_mldof_walking)
humanoid_mldof_gtest(test_canvas viz/test_canvas.cpp LINK humanoid_mldof_viz)
humanoid_mldof_gtest(test_bench benchmark/test_bench.cpp LINK humanoid_mldof_benchmark)
humanoid_mldof_gtest(test_ompl_peers benchmark/test_ompl_peers.cpp LINK humanoid_mldof_benchmark)
humanoid_mldof_gtest(test_walk_judge benchmark/test_walk_judge.cpp LINK humanoid_mldof_benchmark)
# `bench --quick`, the tool itself, as a smoke test.
target_compile_definitions(test_bench PRIVATE HUMANOID_MLDOF_BENCH_TOOL="$<TARGET_FILE:bench>")
add_dependencies(test_bench bench)

# The whole chain: plan -> walk -> the executed motion checked against the map.
humanoid_mldof_gtest(test_plan_and_walk integration/test_plan_and_walk.cpp
                     LINK humanoid_mldof_planning humanoid_mldof_walking)
humanoid_mldof_gtest(test_walk_joints integration/test_walk_joints.cpp
                     LINK humanoid_mldof_planning humanoid_mldof_walking humanoid_mldof_world)

# rostests: test nodes are built here, launched by the .test files.
add_subdirectory(rostest)
