# The 1401 raw material feed hopper at the GCI stockyard (seed 3.4, 4.5.2): a mobile
# conveyor drops coal at ~500 t/h into a square hopper with 45 deg walls, fitted with the
# 1.5 m radius curved chute insert, onto the 1401 belt. The seed's trial blocked almost at
# once. Geometry and guesses (the feed's direction among them): meshes/hopper_1401.stl from
# tools/make_meshes.py.
name: hopper_1401
gravity: [0.0, 0.0, -9.81]

solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step: auto
  time_step_factor: 0.05
  characteristic_velocity: 8.0   # m/s: the fall from the mobile conveyor (3.2 m)
  particle_capacity: 12000

materials:
  coal:
    library: coal                # calibrated to the seed's 41 deg (10 wt % moisture)
  steel:
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.3
    friction: 0.6
    rolling_friction: 0.1
    hardness: 1.5e9              # mild steel (~150 HB); wear keys are guesses
    archard_coefficient: 1.0e-5
    finnie_coefficient: 1.0e-4
  rubber:
    density: 1200.0
    youngs_modulus: 2.0e8
    poisson_ratio: 0.45
    restitution: 0.3
    friction: 0.7
    rolling_friction: 0.1

interactions:
  - materials: [coal, steel]
    friction: 0.6                # seed 5.3

meshes:
  - name: hopper
    file: ../../meshes/hopper_1401.stl
    units: mm
    material: steel

belts:
  - name: mobile_conveyor
    material: rubber
    centre: [-2.55, 0.0, 3.2]
    direction: [1.0, 0.0, 0.0]   # along the 1401 centre line (seed 3.4.7.2), over the curve
    width_axis: [0.0, 1.0, 0.0]
    length: 2.5
    width: 1.0
    speed: 2.5                   # guess
  - name: belt_1401
    material: rubber
    centre: [1.0, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 4.0
    width: 1.2
    speed: 2.0                   # guess

cylinders:
  - name: mobile_head_pulley
    material: rubber
    centre: [-1.3, 0.0, 2.9]
    axis: [0.0, 1.0, 0.0]
    radius: 0.3
    length: 1.1
    follow_belt: mobile_conveyor

feeders:
  - name: stockyard_coal
    material: coal
    mass_flow: 500.0             # t/h (seed 3.4.7.1)
    region: {lower: [-3.6, -0.35, 3.24], upper: [-2.0, 0.35, 3.45]}
    on_belt: mobile_conveyor
    # "A broad size distribution" (seed 3.4): lumps of 30-70 mm (guess; fines left out).
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}
    seed: 5

outlets:
  - name: belt_1401_out
    lower: [2.9, -1.0, -1.0]
    upper: [4.0, 1.0, 1.0]

sensors:
  impact_grid: {lower: [-1.6, -1.6, -0.1], upper: [3.0, 1.6, 3.6], cell_size: 0.1}
  microphones:
    - {name: mic_1401, position: [2.5, 1.5, 1.5]}  # guess
