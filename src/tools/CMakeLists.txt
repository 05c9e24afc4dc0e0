# Offline command-line tools: `rosrun humanoid_mldof <tool>` runs them, no ROS master needed.
# Their shared command-line conventions (cli_args.h).
add_library(humanoid_mldof_cli STATIC cli_args.cpp)
target_compile_options(humanoid_mldof_cli PRIVATE ${HUMANOID_MLDOF_WARNINGS})

# humanoid_mldof_tool(NAME LINK libs...) builds src/tools/NAME.cpp.
function(humanoid_mldof_tool name)
  cmake_parse_arguments(ARG "" "" "LINK" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} humanoid_mldof_cli ${ARG_LINK})
  target_compile_options(${name} PRIVATE ${HUMANOID_MLDOF_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

humanoid_mldof_tool(model_info LINK humanoid_mldof_model)
humanoid_mldof_tool(scenario_to_octomap LINK humanoid_mldof_world)
humanoid_mldof_tool(bench_collision LINK humanoid_mldof_collision humanoid_mldof_world)
humanoid_mldof_tool(plan LINK humanoid_mldof_planning humanoid_mldof_walking humanoid_mldof_viz)
humanoid_mldof_tool(walk LINK humanoid_mldof_planning humanoid_mldof_walking humanoid_mldof_collision humanoid_mldof_world humanoid_mldof_viz nlohmann_json::nlohmann_json)
humanoid_mldof_tool(bench LINK humanoid_mldof_benchmark)
humanoid_mldof_tool(bench_maps LINK humanoid_mldof_planning humanoid_mldof_world)
humanoid_mldof_tool(sway LINK humanoid_mldof_walking)
