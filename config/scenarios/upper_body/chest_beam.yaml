# A beam across the whole width with its underside at 1.20 m, 0.3 m deep: lower than the head
# top at the lowest walkable waist (0.39 m + 0.89 m = 1.28 m), so the waist alone cannot clear it;
# bending the chest forward lowers the head (its top back edge: chest pivot at waist + 0.11 m,
# then 0.78 cos(p) + 0.09 sin(p): 1.16 m at waist 0.39 m and 40 deg). The beam extends beyond
# the bounds, so there is no way around. Needs config/planner_upper_body.yaml (chest level).
name: chest_beam
bounds: {x: [-1.0, 4.0], y: [-1.5, 1.5]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.3, 4.0, 0.2], center: [1.6, 0.0, 1.3]}   # x in [1.45, 1.75], z in [1.2, 1.4]
