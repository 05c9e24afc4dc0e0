# A 2.4 m wide corridor (walls at |y| in [1.2, 1.3]) crossed by three beams at different heights,
# each spanning wall to wall.
# Solvable: with the head top at (waist + 0.89) m, beam 1 (underside 1.40 m) needs waist <= ~0.50,
# beam 2 (1.30 m) waist <= ~0.40, beam 3 (1.50 m) waist <= ~0.60; all inside 0.33-0.67 m, and the
# robot (about 0.67 m wide) keeps clear of the walls with its centre anywhere in the bounds
# (|y| <= 0.8 leaves >= 0.03 m each side).
name: corridor_beams
bounds: {x: [-0.5, 5.5], y: [-0.8, 0.8]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 5.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [6.0, 0.1, 1.0], center: [2.5, 1.25, 0.5]}    # left wall
  - {size: [6.0, 0.1, 1.0], center: [2.5, -1.25, 0.5]}   # right wall
  - {size: [0.2, 2.6, 0.2], center: [1.0, 0.0, 1.5]}     # beam 1, underside 1.40 m
  - {size: [0.2, 2.6, 0.2], center: [2.5, 0.0, 1.4]}     # beam 2, underside 1.30 m
  - {size: [0.2, 2.6, 0.2], center: [4.0, 0.0, 1.6]}     # beam 3, underside 1.50 m
