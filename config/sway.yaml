# How far the executed walk strays from the planned path, per kind of motion
# (include/humanoid_mldof/collision/sway_margins.h). Measured with the walking pattern generator:
#   rosrun humanoid_mldof sway            (per waist height; --yaml prints the maxima below)
# = the largest deviation of base_link from the commands' arcs in the robot frame of the nearest
# path point, over walks of that kind (planner inputs and long moves) at waist heights 0.39 to
# 0.67 m. The collision model uses each value + safety_margin (yaw: + safety_margin / 0.3 m).
# test_sway re-measures and fails if the walker strays farther than these margins.
safety_margin: 0.01   # [m]
# Measured (`rosrun humanoid_mldof sway --yaml`, 2026-12-18, with walking.yaml's
# zmp_inward_offset 0.05 m: the single-support ZMP reference 5 cm inside the support sole's
# centre, towards the other foot): lateral 0.037-0.046 m for every walking kind (largest at the
# lowest waist; with the ZMP reference at the sole centre it was 0.080-0.090 m); fore-aft
# 0.009-0.035 m (mostly the standing offset that puts the CoM over the feet); yaw 0.5 deg for
# turns, 6.6 deg for mixed moves (the base yaw is the feet's mean, which lags a turn by up to a
# step's toe-out). forward's yaw 0.5 deg is not from --yaml: it is `sway --transitions`'s excess
# (2.36 deg at 0.45 m waist on a forward stretch that flows into a turn, 1.89 deg of it within
# the safety margin): the short walk checks such stretches as forward (test_sway).
# With toe-in (walking.yaml's max_turn_inward 15 deg: turns alternate the feet at 15 deg a step
# instead of the inner foot closing up) the mixed walks' arcs at the lowest waist sway more:
# any 0.0460 / 0.0351 m (was 0.0436 / 0.0312 m without toe-in), turn's fore-aft 0.0308 m (was
# 0.0303 m); every other value unchanged.
any:      {lateral: 0.0460, fore_aft: 0.0351, yaw_deg: 6.574}
forward:  {lateral: 0.0425, fore_aft: 0.0261, yaw_deg: 0.5}
backward: {lateral: 0.0426, fore_aft: 0.0261, yaw_deg: 0.0}
sideways: {lateral: 0.0404, fore_aft: 0.0266, yaw_deg: 0.0}
turn:     {lateral: 0.0427, fore_aft: 0.0308, yaw_deg: 0.500}
waist:    {lateral: 0.0001, fore_aft: 0.0261, yaw_deg: 0.0}
