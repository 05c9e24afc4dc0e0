# A wall across the whole area with one 0.9 m wide gap (y in [-0.2, 0.7], off the start-goal line).
# Solvable: the robot is about 0.67 m wide at the hands in half-sitting (0.51 m at the shoulders),
# so it fits through facing forward with ~0.1 m each side, or sideways (about 0.4 m deep) with more.
# The wall (1.8 m) is taller than the head at the highest waist (1.56 m) and extends 0.5 m beyond
# the bounds, so the gap is the only way through.
# Box faces lie on multiples of 0.1 m so the voxels match the boxes at 0.02 m and 0.05 m.
name: narrow_gap
bounds: {x: [-1.0, 4.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.1, 2.3, 1.8], center: [1.55, -1.35, 0.9]}   # wall, y in [-2.5, -0.2]
  - {size: [0.1, 1.8, 1.8], center: [1.55, 1.6, 0.9]}     # wall, y in [0.7, 2.5]
  - {size: [0.4, 0.4, 0.5], center: [0.8, -0.9, 0.25]}    # crate beside the approach
