# Multi-level DOF RRT parameters: Table I of Yoshida 2005 ("Humanoid Motion Planning using
# Multi-Level DOF Exploitation based on Randomized Method") plus longer inputs in free space (one
# departure from Table I, see levels below; config/planner_table1.yaml is the paper's set
# exactly). Units: metres; angles in DEGREES (converted to radians at load).
# Every key is required except joint_groups, free_space_inputs and
# free_space_inputs_near_obstacles; unknown keys are rejected so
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
# Not in Table I: after the post-processing, a standing waist change becomes a ramp walked on
# the leg before it (lowering) or after it (raising) where that leg is free at every height in
# between and takes long enough for the change (planning/waist_ramp.h; the walker changes the
# height while walking a move with dz). Optional, default false (config/planner_table1.yaml:
# every waist change standing, as in the paper).
waist_change_while_walking: true
# Not in Table I: the tree's path is also given a skeleton, as OMPL users post-process any path
# (planning/path_skeleton.h: og::PathSimplifier reduceVertices + shortcutPath on each run at one
# waist height, its segments checked as the walker walks them facing their way: turn at a
# vertex, walk straight; where that is blocked the tree's own states or the simplifier's
# sidestep). false: only the tree's path is post-processed; true: only the skeleton (the tree's
# path where shortenWalk finds no walk along the skeleton, or the path moves joints); both: both,
# the walk estimated cheaper kept. 20 seeds, false / true / both: paper_table1 36.0 / 36.8 /
# 35.2 s, cluttered_room 60.0 / 47.6 / 46.4 s, furnished_doorway 32.8 / 35.2 / 32.8 s,
# narrow_opening 46.0 / 45.2 / 44.0 s; plan() on paper 4.9 / 4.6 / 9.1 ms (README "Short walks").
# Optional, default false.
path_skeleton: both
# Not in Table I: the free-space inputs are tried near obstacles too (from nodes whose own step
# showed some clearance around them, not in tight spots), their step checked coarse to fine
# (PlanningContext::bisectedMotionFree, the whole swept volume covered); false: only where the
# whole sweep is clear. Optional, default false (config/planner_table1.yaml has no
# free-space inputs).
free_space_inputs_near_obstacles: true

# Joint groups a level may control, {name: [joint names]}: e.g. the torso for a later level.
# Only groups some level names in its dofs become part of the planned state.
joint_groups:
  torso: [chest_yaw_joint, chest_pitch_joint]

# DOF levels, in order. levels[0] is the base level (trigger: none). At every state the active
# level is the LAST level whose trigger part previews an obstacle within D, else levels[0].
# dofs: x, y, theta, z or a joint-group name; each input gives one value per dof (robot frame,
# over one step). A z input stops walking and changes the waist height.
# When a level drops (the preview clears), the DOFs it added keep their values: the node keeps
# its waist height and the robot walks on at it until a preview lets it change z again. The
# single-tree planners' goal is the pose (x, y, theta) (Table I gives no goal waist height); a
# tree that arrives crouched ends with one collision-checked waist command back to nominal.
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
    # Not in Table I: the same moves, longer. Where nothing occupied lies within the step's
    # largest body displacement (its whole swept volume is clear) one proximity query accepts
    # them; near obstacles (free_space_inputs_near_obstacles) their step is checked like a
    # Table I input's, so the tree grows in long strides wherever they fit (as RRT-Connect's
    # range does) and takes the Table I inputs where they do not.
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
