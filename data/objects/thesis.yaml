# The 13 objects of thesis Table 4.1 (section 4.1), approximated by primitive shapes
# that exactly fill the table's bounding box, plus the two second poses the thesis
# used (box_upright with configuration C3, water_bottle_upright with C2): 15
# object-poses. Format: docs/formats.md. size_m = [w, l, h] as the object lies:
# w <= l on the table, h normal to it. Masses from Table 4.1.
objects:
  - name: apple
    shape: ellipsoid
    size_m: [0.075, 0.075, 0.063]
    mass_kg: 0.060
    friction: 0.6
  - name: banana
    # Table 4.1 lists 18.5 x 3.5 x 3.3 cm; reordered so that w <= l.
    shape: capsule
    axis: l
    size_m: [0.035, 0.185, 0.033]
    mass_kg: 0.048
    friction: 0.6
  - name: box
    shape: box
    size_m: [0.14, 0.18, 0.051]
    mass_kg: 0.063
    friction: 0.5
  - name: cbox
    shape: box
    size_m: [0.065, 0.065, 0.057]
    mass_kg: 0.300
    friction: 0.5
  - name: red_box
    shape: box
    size_m: [0.057, 0.126, 0.159]
    mass_kg: 0.061
    friction: 0.5
  - name: blue_box
    shape: box
    size_m: [0.074, 0.153, 0.125]
    mass_kg: 0.093
    friction: 0.5
  - name: orange_box
    shape: box
    size_m: [0.044, 0.225, 0.285]
    mass_kg: 0.118
    friction: 0.5
  - name: pasta_pack
    shape: box
    size_m: [0.065, 0.114, 0.182]
    mass_kg: 0.510
    friction: 0.6
  - name: plastic_bottle
    shape: cylinder
    axis: h
    size_m: [0.09, 0.09, 0.342]
    mass_kg: 0.043
    friction: 0.4
  - name: spray_bottle
    shape: cylinder
    axis: h
    size_m: [0.05, 0.05, 0.185]
    mass_kg: 0.094
    friction: 0.4
  - name: candy_tube
    shape: cylinder
    axis: h
    size_m: [0.036, 0.036, 0.228]
    mass_kg: 0.012
    friction: 0.4
  - name: teddy_bear
    # A sitting plush bear (docs/sim.md, "Soft objects"): a round body, the head on it
    # leaning forward over the belly on a springy neck, the arms at its sides down to the
    # table, the legs side by side forward along l; a plush surface. The parts' boxes
    # span Table 4.1's box; the head's crown is over the box centre.
    shape: compound
    size_m: [0.20, 0.22, 0.173]
    mass_kg: 0.134
    friction: 0.9
    soft: {stiffness_npm: 300, damping_ratio: 10}
    parts:
      - {name: body, shape: ellipsoid, size_m: [0.16, 0.17, 0.12], center_m: [0, -0.025, -0.0265]}
      - {name: head, shape: sphere, size_m: [0.09, 0.09, 0.09], center_m: [0, 0, 0.0415], joint: {anchor_m: [0, -0.01, 0.01], stiffness_nm_per_rad: 0.1, damping_nms_per_rad: 0.005}}
      - {name: left_arm, shape: ellipsoid, size_m: [0.06, 0.07, 0.09], center_m: [-0.07, -0.025, -0.0415]}
      - {name: right_arm, shape: ellipsoid, size_m: [0.06, 0.07, 0.09], center_m: [0.07, -0.025, -0.0415]}
      - {name: left_leg, shape: capsule, axis: l, size_m: [0.06, 0.13, 0.06], center_m: [-0.02, 0.045, -0.0565]}
      - {name: right_leg, shape: capsule, axis: l, size_m: [0.06, 0.13, 0.06], center_m: [0.02, 0.045, -0.0565]}
  - name: water_bottle
    # Lying on its side (configuration C1).
    shape: cylinder
    axis: l
    size_m: [0.072, 0.237, 0.072]
    mass_kg: 0.127
    friction: 0.4
  - name: box_upright
    # The box stood on its long narrow face (configuration C3).
    shape: box
    size_m: [0.051, 0.18, 0.14]
    mass_kg: 0.063
    friction: 0.5
  - name: water_bottle_upright
    # Standing (configuration C2).
    shape: cylinder
    axis: h
    size_m: [0.072, 0.072, 0.237]
    mass_kg: 0.127
    friction: 0.4
