# Yoshida 2005, Table I: the seed paper's scenario, read in metres ("Environment size +-500 x +-300"
# is taken as +-5 m x +-3 m).
# Solvable: Obstacle 1 (0.6 m tall, y in [-0.5, 0.5]) is walked around; Obstacle 2 spans the whole
# width with its underside at 1.4 m, below the head top at half-sitting (1.54 m at waist 0.649 m),
# so the robot must lower its waist: at waist 0.449 m the head top is at 1.34 m (0.06 m clearance),
# well inside the waist range 0.33-0.67 m.
name: paper_table1
bounds: {x: [-5.0, 5.0], y: [-3.0, 3.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.5, y: 1.0, theta_deg: -90.0}
obstacles:
  - {size: [0.2, 1.0, 0.6], center: [1.0, 0.0, 0.3]}   # Obstacle 1: on the floor
  - {size: [0.2, 6.0, 0.2], center: [2.0, 0.0, 1.5]}   # Obstacle 2: hanging beam, underside 1.4 m
