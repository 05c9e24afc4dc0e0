# The footsteps of a walk: sole poses on the ground, in order of touch-down.
Header header                    # frame_id: odom
geometry_msgs/Pose2D[] poses
uint8 LEFT=0
uint8 RIGHT=1
uint8[] sides
float64[] touchdown              # [s] from the walk's start
