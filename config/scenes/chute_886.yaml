# The 886 head chute on the sinter plant's blended ore line (seed 8.4.3): a rock box shelf
# takes the stream's impact on retained material; wet fines (6 wt %) build up on it. The
# particle-particle channel records high-energy contacts (the seed's Fig. 174). Geometry and
# guesses: meshes/chute_886.stl from tools/make_meshes.py.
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
    library: sinter_fines        # calibrated to 36 deg at 4 wt %
    moisture: 6.0                # seed Table 7, 886 HC (its target angle is 38 deg)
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

interactions:
  - materials: [fines, steel]
    friction: 0.4                # seed Table 7, 886 HC

meshes:
  - name: chute
    file: ../../meshes/chute_886.stl
    units: mm
    material: steel

belts:
  - name: belt_886
    material: rubber
    centre: [-1.5, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 3.0
    width: 1.2
    speed: 2.5                   # guess
  - name: receiving_belt
    material: rubber
    centre: [-1.2, 0.0, -3.9]
    direction: [-1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 4.0
    width: 1.4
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
    region: {lower: [-2.5, -0.45, 0.03], upper: [-0.9, 0.45, 0.2]}
    on_belt: belt_886
    # Parcels of 40 +- 5 mm for the 8 +- 2 mm fines (coarse graining, 5x; capillary
    # cohesion per parcel is then too weak by about the size ratio: see roll_feeder.yaml).
    size: {distribution: normal, mean: 0.04, std: 0.005, min: 0.03, max: 0.05}
    seed: 6

outlets:
  - name: receiving_out
    lower: [-4.5, -1.5, -5.0]
    upper: [-3.1, 1.5, -2.5]

sensors:
  impact_grid: {lower: [-0.8, -0.8, -4.0], upper: [1.5, 0.8, 0.7], cell_size: 0.1}
  pp_energy_threshold: 0.2       # J: high-energy particle-particle contacts (seed Fig. 174)
  microphones:
    - {name: mic_886, position: [2.4, 0.0, -1.0]}  # guess
