# HRP-2 half-sitting [rad] (reference facts: legs [0,0,-26,50,-24,0] deg, arms
# [15,+-10,0,-30,0,0,10] deg), as joint_state_publisher's initial positions.
zeros:
  r_hip_yaw_joint: 0.000000
  r_hip_roll_joint: 0.000000
  r_hip_pitch_joint: -0.453786
  r_knee_joint: 0.872665
  r_ankle_pitch_joint: -0.418879
  r_ankle_roll_joint: 0.000000
  l_hip_yaw_joint: 0.000000
  l_hip_roll_joint: 0.000000
  l_hip_pitch_joint: -0.453786
  l_knee_joint: 0.872665
  l_ankle_pitch_joint: -0.418879
  l_ankle_roll_joint: 0.000000
  chest_yaw_joint: 0.000000
  chest_pitch_joint: 0.000000
  head_yaw_joint: 0.000000
  head_pitch_joint: 0.000000
  r_shoulder_pitch_joint: 0.261799
  r_shoulder_roll_joint: -0.174533
  r_shoulder_yaw_joint: 0.000000
  r_elbow_joint: -0.523599
  r_wrist_yaw_joint: 0.000000
  r_wrist_pitch_joint: 0.000000
  r_gripper_joint: 0.174533
  l_shoulder_pitch_joint: 0.261799
  l_shoulder_roll_joint: 0.174533
  l_shoulder_yaw_joint: 0.000000
  l_elbow_joint: -0.523599
  l_wrist_yaw_joint: 0.000000
  l_wrist_pitch_joint: 0.000000
  l_gripper_joint: 0.174533
