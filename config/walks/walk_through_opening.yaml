# walk --commands: the same walk as tuck_through_opening.yaml with the nominal arms (collides).
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
commands:
  - {type: move, dx: 2.2}
