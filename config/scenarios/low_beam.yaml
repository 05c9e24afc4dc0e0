# A beam across the whole width with its underside at 1.30 m, 0.4 m deep.
# Solvable only with a lowered waist: the head top is 1.54 m at the half-sitting waist 0.649 m and
# drops one-for-one with the waist (the legs bend, the upper body keeps its posture): at waist
# 0.40 m it is at 1.29 m, at 0.35 m at 1.24 m (0.06 m clearance); the waist range goes down to
# 0.33 m. The beam extends 0.5 m beyond the bounds on both sides, so there is no way around.
name: low_beam
bounds: {x: [-1.0, 4.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.0, y: 0.5, theta_deg: 0.0}
obstacles:
  - {size: [0.4, 5.0, 0.2], center: [1.6, 0.0, 1.4]}   # x in [1.4, 1.8], z in [1.3, 1.5]
