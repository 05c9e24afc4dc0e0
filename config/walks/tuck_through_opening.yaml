# walk --commands: tuck the arms (shoulder roll 0: arms straight down), walk through the opening
# of config/walks/arm_opening.yaml, arms back to half-sitting on the far side.
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
commands:
  - {type: joints, joints_deg: {l_shoulder_roll_joint: 0, r_shoulder_roll_joint: 0}}
  - {type: move, dx: 2.2}
  - {type: joints, joints_deg: {l_shoulder_roll_joint: 10, r_shoulder_roll_joint: -10}}
