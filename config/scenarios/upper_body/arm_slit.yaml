# A wall across the whole area with one opening 0.76 m wide, narrower than the robot walking
# forward with its arms at half-sitting in the planner's model (hands 0.67 m apart, grown by the
# walking sway on each side: 0.78 m, test_openings), wide enough with both arms tucked in
# (shoulder roll inward, pitch back).
# The wall is taller than the head and extends beyond the bounds: the slit is the only way.
# Needs config/planner_upper_body.yaml (arm levels).
name: arm_slit
bounds: {x: [-1.0, 4.0], y: [-1.5, 1.5]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.2, 2.0, 1.8], center: [1.6, -1.38, 0.9]}   # wall, y in [-2.38, -0.38]
  - {size: [0.2, 2.0, 1.8], center: [1.6, 1.38, 0.9]}    # wall, y in [0.38, 2.38]
