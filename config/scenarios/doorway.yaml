# A 2 m high wall across the whole area with an ordinary 0.85 m doorway (y in [-0.425, 0.425]).
# The robot is 0.67 m wide at the hands; with the walker's lateral sway the model of a forward
# walk needs 0.78 m standing in it (test_openings), 3.5 cm to spare on each side at 0.85 m: the
# planner walks straight through facing forward (the model of a sidestep: 0.42 m).
# The wall extends 0.5 m beyond the bounds, so the doorway is the only way through.
name: doorway
bounds: {x: [-1.0, 4.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.1, 2.075, 2.0], center: [1.55, -1.4625, 1.0]}   # wall, y in [-2.5, -0.425]
  - {size: [0.1, 2.075, 2.0], center: [1.55, 1.4625, 1.0]}    # wall, y in [0.425, 2.5]
