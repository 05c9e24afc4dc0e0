# A 6 m x 6 m room (the bounds are its walls) with furniture on the floor, one yawed, and a
# hanging lamp.
# Solvable: a robot footprint of radius 0.4 m (half-width 0.36 m at the hands plus margin) has a
# free route from start to goal around the furniture (checked by test_world); the lamp (underside
# 1.45 m) can be passed under with the waist at or below 0.55 m or walked around.
name: cluttered_room
bounds: {x: [-3.0, 3.0], y: [-3.0, 3.0]}
resolution: 0.02
start: {x: -2.2, y: -2.2, theta_deg: 0.0}
goal: {x: 2.2, y: 2.2, theta_deg: 90.0}
obstacles:
  - {size: [1.2, 0.8, 0.7], center: [0.0, 0.0, 0.35]}                 # table
  - {size: [0.5, 0.5, 0.9], center: [0.0, 1.0, 0.45]}                 # chair
  - {size: [0.4, 2.0, 1.8], center: [-2.6, 1.0, 0.9]}                 # shelf against the wall
  - {size: [1.0, 0.6, 1.0], center: [2.0, -0.5, 0.5]}                 # cabinet
  - {size: [0.6, 0.6, 0.6], center: [-1.2, -1.0, 0.3]}                # crate
  - {size: [0.4, 0.4, 0.4], center: [1.0, 1.6, 0.2]}                  # small crate
  - {size: [2.0, 0.8, 0.8], center: [1.0, -2.3, 0.4], yaw_deg: 20.0}  # sofa, turned
  - {size: [0.6, 0.6, 0.3], center: [-1.0, 1.0, 1.6]}                 # hanging lamp
