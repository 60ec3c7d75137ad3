# The table alone: the segmenter must report no objects.
table:
  top_z_m: -0.02
  thickness_m: 0.04
  center_xy_m: [0.7, 0.0]
  size_xy_m: [1.0, 1.2]
objects: []
