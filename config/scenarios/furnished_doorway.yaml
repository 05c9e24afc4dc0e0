# Two furnished rooms (6 m x 4 m in all, the bounds are the outer walls) joined by a 0.85 m doorway
# (y in [-0.425, 0.425]) in the 2 m high partition at x = 3. The robot walks from the first
# room, past a table and a chair, through the doorway (the model of a forward walk needs 0.78 m,
# a sidestep 0.42 m), and around a cabinet and a
# sofa to the goal beside the bookshelf in the second room. The partition extends 0.5 m beyond
# the bounds, so the doorway is the only way through.
name: furnished_doorway
bounds: {x: [0.0, 6.0], y: [-2.0, 2.0]}
resolution: 0.02
start: {x: 0.8, y: 0.0, theta_deg: 0.0}
goal: {x: 5.0, y: 1.4, theta_deg: 90.0}
obstacles:
  - {size: [0.1, 2.075, 2.0], center: [3.0, -1.4625, 1.0]}    # partition, y in [-2.5, -0.425]
  - {size: [0.1, 2.075, 2.0], center: [3.0, 1.4625, 1.0]}     # partition, y in [0.425, 2.5]
  - {size: [1.2, 0.8, 0.75], center: [1.6, -1.3, 0.375]}      # table
  - {size: [0.5, 0.5, 0.9], center: [1.4, 1.3, 0.45]}         # chair
  - {size: [0.4, 1.2, 1.8], center: [0.2, 1.4, 0.9]}          # shelf against the wall
  - {size: [0.6, 0.6, 1.0], center: [3.8, 1.0, 0.5]}          # cabinet beside the doorway
  - {size: [2.0, 0.8, 0.8], center: [4.6, -1.5, 0.4]}         # sofa
  - {size: [0.4, 1.2, 1.8], center: [5.8, 0.4, 0.9]}          # bookshelf
  - {size: [0.8, 0.6, 0.5], center: [5.0, -0.5, 0.25]}        # low table
