# An opening narrower than the hands' 0.67 m span, for the walker's upper-body commands: two walls
# across the path at x = 1.0 m leave a 0.64 m gap (y in [-0.32, 0.32]) from the floor to 2 m.
# The body is 0.51 m wide at the shoulders: with the arms hanging straight (shoulder roll 0) it
# passes facing forward, with the nominal arms (shoulder roll 10 deg out) the arms hit the walls.
# Walk it with config/walks/tuck_through_opening.yaml (free) or walk_through_opening.yaml (hits).
name: arm_opening
bounds: {x: [-1.0, 4.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 2.2, y: 0.0, theta_deg: 0.0}
obstacles:
  - {size: [0.2, 1.5, 2.0], center: [1.0, -1.07, 1.0]}   # wall, y in [-1.82, -0.32]
  - {size: [0.2, 1.5, 2.0], center: [1.0, 1.07, 1.0]}    # wall, y in [0.32, 1.82]
