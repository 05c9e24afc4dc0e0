# One command for the walking pattern generator, RELATIVE to the robot's pose at the end of the
# previous command (robot frame base_footprint, REP-103 units).
uint8 MOVE=0          # walk by (dx, dy, dtheta); with dz != 0 the waist height changes by dz
                      # while walking (no stop; the move must take long enough for it)
uint8 WAIST_HEIGHT=1  # stop, change the waist height by dz, continue
uint8 JOINTS=2        # stop (feet side by side), move the named upper-body joints to ABSOLUTE
                      # joint_positions, continue; joints not named keep their positions, and
                      # the posture persists through the moves after it
uint8 type
float64 dx            # [m] forward
float64 dy            # [m] left
float64 dtheta        # [rad] counter-clockwise
float64 dz            # [m] waist height change (WAIST_HEIGHT, or MOVE: while walking)
string[] joint_names        # URDF names of upper-body joints (JOINTS only)
float64[] joint_positions   # [rad] their targets, within the URDF limits (JOINTS only)
