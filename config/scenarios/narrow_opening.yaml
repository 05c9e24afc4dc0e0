# A 2 m high wall across the whole area with a 0.60 m opening (y in [-0.3, 0.3]): narrower than
# the robot (0.67 m at the hands), which passes only sideways (about 0.36 m deep with its soles;
# the model of a sidestep is 0.42 m deep: fore-aft sway + margins, test_openings). Start and goal
# face the wall, so the robot turns to sidestep through.
# The wall extends 0.5 m beyond the bounds, so the opening is the only way through.
name: narrow_opening
bounds: {x: [-1.0, 4.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.1, 2.2, 2.0], center: [1.55, -1.4, 1.0]}   # wall, y in [-2.5, -0.3]
  - {size: [0.1, 2.2, 2.0], center: [1.55, 1.4, 1.0]}    # wall, y in [0.3, 2.5]
