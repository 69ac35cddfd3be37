# The 1401 hopper's curved insert as it was designed (seed 3.4.3-3.4.5, lines 1677-1735): in
# 2D, on a longitudinal cross-section of the hopper and conveyor (seed 1717, Fig 64-65), with
# the coal falling from height onto the curve (seed 1681-1708, Fig 59-62), which turns it
# towards the 1401 belt's travel through the 0.61 m exit. The 2D design in 3D: a 0.3 m slice
# of the plant CAD (meshes/hopper_1401/, the same meshes as hopper_1401.yaml) along the 1401's
# centre line, between two frictionless side walls standing for the 2D code's plane (plane
# flow: nothing moves or spreads across it), six lump diameters apart. The slice holds the
# x-z section the design was drawn on: the +-x hopper walls, the insert's centre, the end
# plate and the belt's flat centre roll; not the hopper's +-y 45 deg walls (0.5-1.5 m off the
# centre line), where the curve's sides meet them and the plant blocked (seed 1778, 1785).
# The stream is the plant's seen in that section: the mobile conveyor's 0.6 m wide load
# falling onto the insert at x -0.95..-0.25 (its throw across the section, along y, is what
# 2D leaves out), at the fall speed from its head (0.45 m above the region: 3 m/s down).
# Mass flow: the plant's 500 t/h spread over the outlet's 1.0 m width (assumed), 150 t/h in
# the 0.3 m slice.
extends: hopper_1401.yaml
name: hopper_1401_2d

materials:
  slice_wall:                    # the 2D code's plane: no friction
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.3
    friction: 0.0

interactions:
  - materials: [coal, steel]
    friction: 0.6                # seed 5.3
  - materials: [coal, slice_wall]
    friction: 0.0
    rolling_friction: 0.0

belts:
  - name: belt_1401
    file: ../../meshes/hopper_1401/belt_1401.stl
    units: mm
    material: rubber
    direction: [1.0, 0.0, 0.0]
    speed: 2.0                   # guess

cylinders: []

planes:
  - {name: slice_left, point: [0.0, -0.15, 0.0], normal: [0.0, 1.0, 0.0], material: slice_wall}
  - {name: slice_right, point: [0.0, 0.15, 0.0], normal: [0.0, -1.0, 0.0], material: slice_wall}

feeders:
  - name: stockyard_coal
    material: coal
    mass_flow: 150.0             # t/h: 500 t/h over 1.0 m, for 0.3 m
    region: {lower: [-0.95, -0.14, 2.8], upper: [-0.25, 0.14, 3.25]}
    velocity: [0.0, 0.0, -3.0]
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}
    seed: 5

outlets:
  - name: belt_1401_out
    lower: [3.0, -1.0, -0.5]
    upper: [4.0, 1.0, 1.0]

sensors:
  impact_grid: {lower: [-1.6, -0.2, -0.1], upper: [3.0, 0.2, 3.6], cell_size: 0.1}
  microphones:
    - {name: mic_1401, position: [2.5, 1.5, 1.5]}  # guess
