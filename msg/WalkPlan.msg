# What the planner hands to the walking pattern generator: an ABSOLUTE start, then RELATIVE
# commands (each relative to the robot at the end of the previous command).
Header header                          # frame_id: the frame of `start` (odom)
geometry_msgs/Pose2D start             # ABSOLUTE base_link pose on the ground at the start
float64 start_waist_height             # [m] base_link height above the soles at the start
humanoid_mldof/WalkCommand[] commands  # RELATIVE moves and waist-height changes, ABSOLUTE
                                       # upper-body joint targets (the walk starts with the
                                       # posture the robot has: walk_state.stop_joint_*)
