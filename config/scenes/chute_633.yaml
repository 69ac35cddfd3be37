# The 633-634 head chute at the BOS plant (seed 6.2, 7.2, 8.4.1): lime at 500 t/h from the
# 633 belt over its head pulley onto an inclined deflector plate, down the lower chute onto
# the 634 belt. Geometry: meshes/chute_633.stl from tools/make_meshes.py, which lists every
# dimension and which of them are guesses (the seed gives none). The curved-insert designs
# extend this file: chute_633_option1.yaml, chute_633_option2.yaml.
name: chute_633
gravity: [0.0, 0.0, -9.81]

solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step: auto
  time_step_factor: 0.05
  characteristic_velocity: 9.0   # m/s: free fall from the belt to 634 (4.2 m)
  particle_capacity: 8000

materials:
  lime:
    library: lime                # calibrated to the seed's 32 deg (config/materials.yaml)
  liner:                         # wear-resistant steel plate (AR400); wear keys are guesses
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.3
    friction: 0.5
    rolling_friction: 0.1
    hardness: 4.0e9              # Pa (~400 HB)
    archard_coefficient: 1.0e-4  # abrasive sliding wear by lime lumps (guess)
    finnie_coefficient: 1.0e-3   # impact erosion (guess)
  rubber:
    density: 1200.0
    youngs_modulus: 2.0e8
    poisson_ratio: 0.45
    restitution: 0.3
    friction: 0.7
    rolling_friction: 0.1

interactions:
  - materials: [lime, liner]
    friction: 0.5                # particle-wall, seed Table 7
  - materials: [lime, rubber]
    friction: 0.7                # guess

meshes:
  - name: chute
    file: ../../meshes/chute_633.stl
    units: mm
    material: liner

belts:
  - name: belt_633
    material: rubber
    centre: [-1.5, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 3.0
    width: 1.2
    speed: 2.6                   # m/s (a live input; guess, see tools/make_meshes.py)
  - name: belt_634
    material: rubber
    centre: [-1.6, 0.0, -4.2]
    direction: [-1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 3.6
    width: 1.6
    speed: 3.0                   # guess

cylinders:
  - name: head_pulley_633
    material: rubber
    centre: [0.0, 0.0, -0.4]
    axis: [0.0, 1.0, 0.0]
    radius: 0.4
    length: 1.3                  # ends 0.1 m clear of the side plates (no pinch)
    follow_belt: belt_633

feeders:
  - name: lime_feed
    material: lime
    mass_flow: 500.0             # t/h (seed 6.2.2; a live input)
    region: {lower: [-2.5, -0.45, 0.04], upper: [-0.9, 0.45, 0.26]}
    on_belt: belt_633
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}  # Table 7
    seed: 1

outlets:
  - name: belt_634_out
    lower: [-4.5, -1.5, -5.5]
    upper: [-3.3, 1.5, -3.0]

sensors:
  impact_grid: {lower: [-1.0, -0.9, -4.4], upper: [2.0, 0.9, 0.9], cell_size: 0.1}
  microphones:
    - name: mic_633              # 1 m outside the deflector plate (the seed's Fig. 178
      position: [2.8, 0.0, -0.5] # position is not given)
