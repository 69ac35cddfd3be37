# The 886 head chute on the sinter plant's blended ore line (seed 8.4.3): the stream from the
# troughed 886 belt strikes wet fines (6 wt %) retained in a rock box on the impact wall; the
# overflow drops onto a rolled spoon that delivers backwards onto the troughed receiving belt
# between skirts. The particle-particle channel records high-energy contacts (the seed's
# Fig. 174). Geometry: meshes/chute_886/ (STEP assembly and one STL per part, mm) from
# tools/cad/chute_886.py; every dimension, seed-derived or assumed, in
# meshes/chute_886/chute_886.md. The head pulley is the analytic cylinder below (its CAD
# shell, head_pulley.stl, is for reference only).
name: chute_886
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
    library: fines_886           # seed Table 7, 886 HC: 38 deg at 6 wt % (calibrated: 38.51
                                 # +- 0.97 deg, 64 heaps, x2 surface tension, level 0.644)
  steel:
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.1
    friction: 0.4
    rolling_friction: 0.1
    hardness: 1.5e9              # wear keys are guesses
    archard_coefficient: 1.0e-5
    finnie_coefficient: 1.0e-4
  rubber:
    density: 1200.0
    youngs_modulus: 2.0e8
    poisson_ratio: 0.45
    restitution: 0.1
    friction: 0.7
    rolling_friction: 0.1

liquid:
  # Coarse graining (parcels 5x the fines, below): a bridge's force grows with the radius and
  # a parcel's weight with its cube, so the water's 0.0728 N/m would make the parcels' cohesion
  # against their weight (the granular Bond number) 25x weaker than the fines'. Surface tension
  # x 5^2 keeps the fines' Bond number (the rule of dem_twin/bench/speed_error.py); the bridge
  # volume follows the parcel's mass, so its reach scales with the size too. The fines' own
  # calibration doubled water's tension (config/materials.yaml, fines_886).
  surface_tension: 3.64          # N/m: 0.0728 x 2 x 25
  max_moisture: 10.0             # wt %: the wettest feed the study and the live input may ask

interactions:
  - materials: [fines, steel]
    friction: 0.4                # seed Table 7, 886 HC

meshes:
  - {name: hood, file: ../../meshes/chute_886/hood.stl, units: mm, material: steel}
  - {name: impact_wall, file: ../../meshes/chute_886/impact_wall.stl, units: mm, material: steel}
  - {name: rock_box, file: ../../meshes/chute_886/rock_box.stl, units: mm, material: steel}
  - {name: back_plate, file: ../../meshes/chute_886/back_plate.stl, units: mm, material: steel}
  - {name: side_plates, file: ../../meshes/chute_886/side_plates.stl, units: mm, material: steel}
  - {name: spoon, file: ../../meshes/chute_886/spoon.stl, units: mm, material: steel}
  - {name: skirts, file: ../../meshes/chute_886/skirts.stl, units: mm, material: steel}

belts:
  - name: belt_886               # troughed carry side, flat over its last 1.2 m at the pulley
    material: rubber
    file: ../../meshes/chute_886/belt_886.stl
    units: mm
    direction: [1.0, 0.0, 0.0]
    speed: 2.5                   # guess
  - name: receiving_belt         # troughed at 35 deg
    material: rubber
    file: ../../meshes/chute_886/receiving_belt.stl
    units: mm
    direction: [-1.0, 0.0, 0.0]
    speed: 2.5                   # guess

cylinders:
  - name: head_pulley_886
    material: rubber
    centre: [0.0, 0.0, -0.4]
    axis: [0.0, 1.0, 0.0]
    radius: 0.4
    length: 1.2                  # ends 0.1 m clear of the side plates (no pinch)
    follow_belt: belt_886

feeders:
  - name: blended_ore
    material: fines
    mass_flow: 400.0             # t/h (guess)
    # Over the troughed part of the belt (x < -1.2 m), above its wings (0.1 m up at y 0.35).
    region: {lower: [-2.8, -0.35, 0.15], upper: [-1.4, 0.35, 0.35]}
    on_belt: belt_886
    # Parcels of 40 +- 5 mm for the 8 +- 2 mm fines (coarse graining, 5x; the liquid's
    # surface tension is scaled to keep the fines' Bond number: see liquid above).
    size: {distribution: normal, mean: 0.04, std: 0.005, min: 0.03, max: 0.05}
    seed: 6

regions:                         # watched by the node's hold-up alarms (config/README.md)
  - name: rock_box               # as dem_twin/reproduce/chute_886.py's ROCK_BOX
    lower: [0.85, -0.7, -1.95]
    upper: [1.4, 0.7, -1.0]

outlets:
  - name: receiving_out
    lower: [-4.5, -1.5, -5.0]
    upper: [-3.1, 1.5, -2.5]

sensors:
  impact_grid: {lower: [-0.8, -0.8, -4.0], upper: [1.5, 0.8, 0.7], cell_size: 0.1}
  pp_energy_threshold: 0.2       # J: high-energy particle-particle contacts (seed Fig. 174)
  microphones:
    - {name: mic_886, position: [2.4, 0.0, -1.0]}  # guess
