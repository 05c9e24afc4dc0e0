# A long course chaining the upper-body scenes with free space between: the chest beam (underside
# 1.20 m), the arm slit, the cluttered doorway with a low lintel, 2.5 - 3 m of open floor between
# them. Where the multi-level idea should pay off most: most of the way only (x, y, theta) is
# needed, each obstacle needs its own few DOFs. Needs config/planner_upper_body.yaml.
name: upper_body_course
bounds: {x: [-1.0, 12.0], y: [-1.5, 1.5]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 11.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.3, 4.0, 0.2], center: [2.0, 0.0, 1.3]}     # beam, underside 1.20 m
  - {size: [0.2, 2.0, 1.8], center: [5.5, -1.38, 0.9]}   # slit wall, y in [-2.38, -0.38]
  - {size: [0.2, 2.0, 1.8], center: [5.5, 1.38, 0.9]}    # slit wall, y in [0.38, 2.38]
  - {size: [0.2, 2.2, 2.0], center: [9.0, -1.7, 1.0]}    # doorway wall, y in [-2.8, -0.6]
  - {size: [0.2, 2.2, 2.0], center: [9.0, 1.7, 1.0]}     # doorway wall, y in [0.6, 2.8]
  - {size: [0.2, 1.2, 0.8], center: [9.0, 0.0, 1.6]}     # lintel, underside 1.20 m
  - {size: [0.4, 0.4, 0.6], center: [8.2, 0.9, 0.3]}     # crate
  - {size: [0.3, 0.3, 0.8], center: [8.0, -0.9, 0.4]}    # bin
  - {size: [0.4, 0.6, 1.2], center: [10.0, 1.0, 0.6]}    # cabinet
