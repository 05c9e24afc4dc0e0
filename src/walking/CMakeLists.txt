# Core module 'walking': see include/humanoid_mldof/walking/.
# One source per line.
humanoid_mldof_core_library(walking
  SOURCES
    walking_config.cpp
    footsteps.cpp
    phase_timeline.cpp
    footstep_sequencer.cpp
    preview_control.cpp
    com_trajectory.cpp
    swing_trajectory.cpp
    pattern_generator.cpp
    walk_splice.cpp
    multibody_zmp.cpp
    motion_check.cpp
    walk_bound.cpp
    sway.cpp
  LINK humanoid_mldof_common humanoid_mldof_model humanoid_mldof_collision Eigen3::Eigen yaml-cpp)
