# The 1004 to 1005 transfer at the sinter plant (seed 3.3, 4.5.1): abrasive raw material
# thrown from the 1004 belt against the alumina-tiled back wall of the head chute and turned
# through 90 deg by a spoon onto the 1005 belt. Geometry and its guesses: meshes/chute_1004.stl
# from tools/make_meshes.py (the seed gives no dimensions).
name: chute_1004
gravity: [0.0, 0.0, -9.81]

solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step: auto
  time_step_factor: 0.05
  characteristic_velocity: 8.0
  particle_capacity: 12000

materials:
  fines:
    library: sinter_fines        # seed Table 7, calibrated to 36 deg
  alumina:                       # back wall tiles (seed Fig. 57); wear keys are guesses
    density: 3900.0
    youngs_modulus: 3.0e11
    poisson_ratio: 0.23
    restitution: 0.1
    friction: 0.4
    rolling_friction: 0.1
    hardness: 1.5e10
    archard_coefficient: 1.0e-5
    finnie_coefficient: 1.0e-4
  rubber:
    density: 1200.0
    youngs_modulus: 2.0e8
    poisson_ratio: 0.45
    restitution: 0.1
    friction: 0.7
    rolling_friction: 0.1

interactions:
  - materials: [fines, alumina]
    friction: 0.4                # seed Table 7

meshes:
  - name: chute
    file: ../../meshes/chute_1004.stl
    units: mm
    material: alumina

belts:
  - name: belt_1004
    material: rubber
    centre: [-1.5, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 3.0
    width: 1.2
    speed: 2.5                   # guess
  - name: belt_1005
    material: rubber
    centre: [0.3, 1.5, -3.2]
    direction: [0.0, 1.0, 0.0]
    width_axis: [1.0, 0.0, 0.0]
    length: 4.0
    width: 1.4
    speed: 2.5                   # guess

cylinders:
  - name: head_pulley_1004
    material: rubber
    centre: [0.0, 0.0, -0.4]
    axis: [0.0, 1.0, 0.0]
    radius: 0.4
    length: 1.4
    follow_belt: belt_1004

feeders:
  - name: raw_mix
    material: fines
    mass_flow: 600.0             # t/h: ~100k t/week (seed 3.3)
    region: {lower: [-2.5, -0.45, 0.03], upper: [-0.9, 0.45, 0.2]}
    on_belt: belt_1004
    # Parcels of 30 +- 5 mm for the 8 +- 2 mm raw mix (coarse graining, see roll_feeder.yaml).
    size: {distribution: normal, mean: 0.03, std: 0.005, min: 0.02, max: 0.04}
    seed: 4

outlets:
  - name: belt_1005_out
    lower: [-1.0, 3.2, -4.5]
    upper: [1.6, 4.5, -2.0]

sensors:
  impact_grid: {lower: [-0.7, -0.9, -3.3], upper: [1.3, 3.1, 0.7], cell_size: 0.1}
  microphones:
    - {name: mic_1004, position: [2.2, 0.0, -1.0]}  # guess: 1 m behind the back wall
