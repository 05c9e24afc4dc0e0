# walking_node's state (latched, 10 Hz and on every change).
uint8 STANDING=0
uint8 WALKING=1
Header header                    # frame_id: odom
uint8 state
geometry_msgs/Pose2D pose        # base_link on the ground now
float64 waist_height             # [m] base_link above the soles now
# Where the robot will stand when the running and queued walks end (= pose when standing): the
# start pose a new plan must have.
geometry_msgs/Pose2D stop_pose
float64 stop_waist_height
# The upper-body joints (URDF names) and their positions [rad] at stop_pose: the posture the next
# walk starts with (joint positions persist from walk to walk until a JOINTS command moves them).
string[] stop_joint_names
float64[] stop_joint_positions
int32 step                       # footsteps begun in the running walk
int32 steps
float64 time                     # [s] into the running walk
float64 duration                 # [s] of the running walk
int32 queued                     # walks waiting behind it
uint8 support                    # 0 double, 1 left, 2 right
uint64 walks_done                # since start
float64 min_zmp_margin           # [m] the running walk's multibody ZMP, least margin inside
                                 # the support polygon (negative: outside)
string last_error                # why the last plan was rejected ("" if none)
