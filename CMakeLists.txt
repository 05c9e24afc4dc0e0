cmake_minimum_required(VERSION 3.16)
project(humanoid_mldof)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Warnings apply to our targets only; third-party headers come in as SYSTEM.
set(HUMANOID_MLDOF_WARNINGS -Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs geometry_msgs sensor_msgs visualization_msgs tf2 tf2_ros
  urdf kdl_parser actionlib message_generation topic_tools rostest)

find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
find_package(kdl_parser REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED cairo)

add_message_files(DIRECTORY msg FILES Octomap.msg WalkCommand.msg WalkPlan.msg)
add_service_files(DIRECTORY srv FILES PlanToGoal.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES humanoid_mldof_common humanoid_mldof_model humanoid_mldof_world humanoid_mldof_collision
            humanoid_mldof_planning humanoid_mldof_walking humanoid_mldof_viz
            humanoid_mldof_benchmark
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs sensor_msgs visualization_msgs tf2_ros message_runtime
  DEPENDS EIGEN3 orocos_kdl urdfdom)

# Where the core finds its data (URDF, config) when no path is given.
set(HUMANOID_MLDOF_SHARE_DIR ${PROJECT_SOURCE_DIR})

# humanoid_mldof_core_library(NAME SOURCES... LINK libs...)
# One library per core module; core modules never see ROS include paths.
function(humanoid_mldof_core_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_library(humanoid_mldof_${name} ${ARG_SOURCES})
  target_include_directories(humanoid_mldof_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(humanoid_mldof_${name} PUBLIC ${ARG_LINK})
  target_compile_options(humanoid_mldof_${name} PRIVATE ${HUMANOID_MLDOF_WARNINGS})
  target_compile_definitions(humanoid_mldof_${name} PUBLIC
    HUMANOID_MLDOF_SHARE_DIR="${HUMANOID_MLDOF_SHARE_DIR}")
endfunction()

# Core modules, in dependency order (each directory is one module).
add_subdirectory(src/common)
add_subdirectory(src/model)
add_subdirectory(src/world)
add_subdirectory(src/collision)
add_subdirectory(src/planning)
add_subdirectory(src/walking)
add_subdirectory(src/viz)
add_subdirectory(src/benchmark)

# Command-line tools (no ROS master needed), the ROS glue library and the ROS nodes.
add_subdirectory(src/tools)
add_subdirectory(src/ros)
add_subdirectory(src/nodes)

if(CATKIN_ENABLE_TESTING)
  add_subdirectory(test)
endif()
