# One object in front of the robot: the default trial of `make run` and
# deployments/sim.yaml (base frame, m and rad). Format: docs/formats.md.
objects:
  - {object: apple, x_m: 0.6, y_m: 0.0, yaw_rad: 0.0}
