# How far the executed walk strays from the planned path, per kind of motion
# (include/humanoid_mldof/collision/sway_margins.h). Measured with the walking pattern generator:
#   rosrun humanoid_mldof sway            (per waist height; --yaml prints the maxima below)
# = the largest deviation of base_link from the commands' arcs in the robot frame of the nearest
# path point, over walks of that kind (planner inputs and long moves) at waist heights 0.39 to
# 0.67 m. The collision model uses each value + safety_margin (yaw: + safety_margin / 0.3 m).
# test_sway re-measures and fails if the walker strays farther than these margins.
safety_margin: 0.01   # [m]
# Measured (sway, 2026-12-15): lateral 0.080-0.090 m for every walking kind (largest at the
# lowest waist: the CoM moves nearly over the support foot at the first step of a walk);
# fore-aft 0.009-0.036 m (mostly the standing offset that puts the CoM over the feet); yaw 0.5 deg
# for turns, 9.9 deg for mixed moves (the base yaw is the feet's mean, which lags a turn by up
# to a step's toe-out).
any:      {lateral: 0.0906, fore_aft: 0.0387, yaw_deg: 9.851}
forward:  {lateral: 0.0897, fore_aft: 0.0261, yaw_deg: 0.0}
backward: {lateral: 0.0898, fore_aft: 0.0261, yaw_deg: 0.0}
sideways: {lateral: 0.0874, fore_aft: 0.0264, yaw_deg: 0.0}
turn:     {lateral: 0.0901, fore_aft: 0.0361, yaw_deg: 0.500}
waist:    {lateral: 0.0001, fore_aft: 0.0261, yaw_deg: 0.0}
