# A doorway 1.2 m wide in a 2 m wall, its lintel's underside at 1.20 m (lower than the head at
# the lowest walkable waist: chest bend needed), with clutter around it: a crate and a bin before
# the door, a cabinet and a stool after it. The wall extends beyond the bounds.
# Needs config/planner_upper_body.yaml.
name: lintel_doorway
bounds: {x: [-1.0, 5.0], y: [-1.8, 1.8]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 4.0, y: -0.6, theta_deg: 0.0}
obstacles:
  - {size: [0.2, 2.2, 2.0], center: [2.0, -1.7, 1.0]}    # wall, y in [-2.8, -0.6]
  - {size: [0.2, 2.2, 2.0], center: [2.0, 1.7, 1.0]}     # wall, y in [0.6, 2.8]
  - {size: [0.2, 1.2, 0.8], center: [2.0, 0.0, 1.6]}     # lintel, z in [1.2, 2.0]
  - {size: [0.4, 0.4, 0.6], center: [1.2, 0.8, 0.3]}     # crate
  - {size: [0.3, 0.3, 0.8], center: [1.0, -0.9, 0.4]}    # bin
  - {size: [0.4, 0.8, 1.2], center: [3.0, 0.9, 0.6]}     # cabinet
  - {size: [0.3, 0.3, 0.5], center: [2.9, -1.2, 0.25]}   # stool
