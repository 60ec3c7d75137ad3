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
    shape: ellipsoid
    size_m: [0.20, 0.22, 0.173]
    mass_kg: 0.134
    friction: 0.9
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
