# Upper-body DOF levels on top of config/planner.yaml (the same base levels, Table I plus the
# free-space inputs): chest pitch, each arm's shoulder pitch and roll, head pitch.
# Multi-level DOF RRT parameters: Table I of Yoshida 2005 ("Humanoid Motion Planning using
# Multi-Level DOF Exploitation based on Randomized Method") plus longer inputs in free space (one
# departure from Table I, see levels below; config/planner_table1.yaml is the paper's set
# exactly). Units: metres; angles in DEGREES (converted to radians at load).
# Every key is required except joint_groups and free_space_inputs; unknown keys are rejected so
# that a typo cannot become a silent default.

# Metric sqrt(dx^2 + dy^2 + w_z dz^2 + w_q sum_i dq_i^2 + w_joint sum djoint^2), q = the yaw
# quaternion (Table I: w_z = 400, w_q = 2).
metric:
  w_z: 400.0
  w_q: 2.0
  w_joint: 1.0            # planned joint groups (none in Table I)

# Collision previewing distance D from the trigger part (Table I: 0.2 m from the head).
preview_distance: 0.2

# Waist height = base_link above the sole plane (Table I "0.33 - 0.67"; the paper does not say
# relative to what, this reading makes Obstacle 2 passable: head top 1.54 m at 0.649 m waist,
# beam underside 1.40 m). Table I's lower end 0.33 m is raised to 0.39 m: below 0.383 m this
# model's legs cannot walk within their joint limits (walking::lowestWalkingWaistHeight();
# test_plan_and_walk checks the range against it). nominal: start and goal waist height,
# 0 = the model's half-sitting.
waist_height:
  min: 0.39
  max: 0.67
  nominal: 0.0

near_enough: 0.1          # NEAR_ENOUGH tolerance, metric units (10 deg ~ 0.123, 0.05 m z ~ 1.0)
goal_bias: 0.05           # probability of sampling the goal (multilevel-rrt / full-rrt)
step_scale: 1.0           # Delta t: every input is scaled by this
max_connect_steps: 1000   # CONNECT gives up after this many Advanced steps
check_step:               # motion checks near obstacles, bridges, shortcuts (1 cm / 1 deg)
  translation: 0.01
  rotation_deg: 1.0
# Post-process the tree's path into the walk the robot makes (planning/short_walk.h): waist
# lowered only where needed, runs of inputs merged into single moves checked along the arc the
# walker executes. false: the tree's inputs are the commands (the paper's raw output).
shortcut: true

# Joint groups the levels below control (URDF joint names, in x^G order).
joint_groups:
  chest: [chest_pitch_joint]
  head: [head_pitch_joint]
  left_arm: [l_shoulder_pitch_joint, l_shoulder_roll_joint]
  right_arm: [r_shoulder_pitch_joint, r_shoulder_roll_joint]

# DOF levels. Base-type levels (x, y, theta, z only): the LAST whose trigger previews an obstacle
# is in force, else levels[0] (the paper's rule). Joint-group levels are ADDITIVE: every one whose
# trigger (any of its parts) previews within its preview_distance adds its DOFs and inputs, so
# several are active at once. A joint-group level that stops previewing keeps only its inputs
# toward the nominal (half-sitting) posture until its joints are back there (planning/level_set.h).
# Joint inputs are in degrees; one input moves one joint by one step.
levels:
  - name: xytheta
    trigger: none
    dofs: [x, y, theta]
    inputs:               # Table I inputs (x, y, theta)
      - [0.05, 0.0, 0.0]
      - [0.0, 0.05, 0.0]
      - [0.0, -0.05, 0.0]
      - [0.0, 0.0, 10.0]
      - [0.0, 0.0, -10.0]
    # Not in Table I: the same moves, longer, used only where nothing occupied lies within the
    # step's largest body displacement (its whole swept volume is clear: one proximity query, no
    # sub-steps). Far from obstacles the tree grows in long strides (as RRT-Connect's range
    # does); near them GEN_STATE falls back to the Table I inputs. No free-space inputs at the
    # head level: there the head is within D of an obstacle, so a long sweep is never clear.
    free_space_inputs:
      - [0.2, 0.0, 0.0]
      - [0.6, 0.0, 0.0]
      - [0.0, 0.2, 0.0]
      - [0.0, -0.2, 0.0]
      - [0.0, 0.0, 45.0]
      - [0.0, 0.0, -45.0]
  - name: xyztheta
    trigger: head
    dofs: [x, y, z, theta]
    inputs:               # Table I inputs (x, y, z, theta). The table prints "(0,0.5,+-0.05,0)":
      - [0.05, 0.0, 0.0, 0.0]    # read as a waist step of +-0.05 m, i.e. (0,0,+-0.05,0).
      - [0.0, 0.05, 0.0, 0.0]
      - [0.0, -0.05, 0.0, 0.0]
      - [0.0, 0.0, 0.05, 0.0]
      - [0.0, 0.0, -0.05, 0.0]
      - [0.0, 0.0, 0.0, 10.0]
      - [0.0, 0.0, 0.0, -10.0]
  - name: chest
    trigger: [head, torso]          # bend forward under a beam the lowest waist does not clear
    dofs: [chest]
    inputs:
      - [10.0]
      - [-10.0]
  - name: head
    trigger: head                   # nod: the head's back edge drops a few cm under a lintel
    preview_distance: 0.15
    dofs: [head]
    inputs:
      - [15.0]
      - [-15.0]
  - name: left_arm
    trigger: [left_hand, left_elbow]  # tuck the arm in through an opening, lift it past an edge
    preview_distance: 0.1           # only close to an obstacle (arms are near walls in doorways)
    dofs: [left_arm]
    inputs:                         # [shoulder pitch, shoulder roll]
      - [10.0, 0.0]
      - [-10.0, 0.0]
      - [0.0, 10.0]
      - [0.0, -10.0]
  - name: right_arm
    trigger: [right_hand, right_elbow]
    preview_distance: 0.1
    dofs: [right_arm]
    inputs:
      - [10.0, 0.0]
      - [-10.0, 0.0]
      - [0.0, 10.0]
      - [0.0, -10.0]
