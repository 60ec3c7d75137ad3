# Five separated objects of several thesis configurations (C1, C2, C3), the tall ones
# farther from the camera (smaller x) so that none hides another. Base frame, m, rad.
table:
  top_z_m: -0.02
  thickness_m: 0.04
  center_xy_m: [0.7, 0.0]
  size_xy_m: [1.0, 1.2]
objects:
  - {object: pasta_pack, x_m: 0.55, y_m: -0.15, yaw_rad: -0.7}
  - {object: spray_bottle, x_m: 0.6, y_m: 0.2, yaw_rad: 0.0}
  - {object: blue_box, x_m: 0.72, y_m: 0.0, yaw_rad: 0.2}
  - {object: cbox, x_m: 0.88, y_m: 0.2, yaw_rad: 0.4}
  - {object: apple, x_m: 0.9, y_m: -0.22, yaw_rad: 0.0}
