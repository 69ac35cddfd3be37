# The demo transfer point (make demo): lime fed onto a feed belt near its head pulley, thrown
# over the pulley into a head chute, onto a receiving belt that carries it out. Geometry in
# meshes/demo_chute.stl (made by tools/make_meshes.py; dimensions listed there).
name: demo_transfer
gravity: [0.0, 0.0, -9.81]

solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step: auto
  time_step_factor: 0.05
  characteristic_velocity: 6.0   # m/s: the stream reaches about 6 m/s at the receiving belt
  particle_capacity: 4000

materials:
  lime:                        # seed Table 7: lime, 50 +- 10 mm, 2400 kg/m3, e 0.3
    density: 2400.0
    youngs_modulus: 1.0e8      # Pa, reduced from ~30 GPa (usual DEM practice; longer step)
    acoustic_youngs_modulus: 2.0e10  # the sound model's: limestone's own (assumed)
    poisson_ratio: 0.25
    restitution: 0.3
    friction: 0.3              # particle-particle (seed Table 7)
    rolling_friction: 0.1
    moisture: 4.0              # wt % (a live input; the scene allows up to liquid.max_moisture)
  steel:
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.3
    friction: 0.5
    rolling_friction: 0.1
    hardness: 1.5e9              # wear keys: guesses, as chute_886.yaml's steel
    archard_coefficient: 1.0e-5
    finnie_coefficient: 1.0e-4
  rubber:
    density: 1200.0
    youngs_modulus: 2.0e8
    poisson_ratio: 0.45
    restitution: 0.3
    friction: 0.7
    rolling_friction: 0.1

liquid:
  max_moisture: 10.0           # wt %: the wettest feed the live input may ask for

interactions:
  - materials: [lime, steel]
    friction: 0.5              # particle-wall (seed Table 7)
  - materials: [lime, rubber]
    friction: 0.7

meshes:
  - name: chute
    file: ../../meshes/demo_chute.stl
    units: mm
    material: steel
    thickness: 0.008           # the sound model's plate (assumed)
    liner_thickness: 0.012     # wear liner, for its remaining life (assumed)

belts:
  - name: feed_belt
    material: rubber
    centre: [-1.0, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    width_axis: [0.0, 1.0, 0.0]
    length: 2.0
    width: 0.8
    speed: 3.0                 # m/s (a live input)
  - name: receiving_belt
    material: rubber
    centre: [0.075, 1.0, -1.8]
    direction: [0.0, 1.0, 0.0]
    width_axis: [1.0, 0.0, 0.0]
    length: 3.0
    width: 0.95
    speed: 2.5

cylinders:
  - name: head_pulley
    material: rubber
    centre: [0.0, 0.0, -0.25]
    axis: [0.0, 1.0, 0.0]
    radius: 0.25
    length: 0.9
    follow_belt: feed_belt     # surface speed = belt speed

feeders:
  - name: lime_feed
    material: lime
    mass_flow: 200.0           # t/h (a live input)
    region: {lower: [-0.9, -0.3, 0.04], upper: [-0.3, 0.3, 0.22]}
    on_belt: feed_belt         # particles start at belt speed
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}
    seed: 1

outlets:
  - name: receiving_belt_end
    lower: [-0.6, 2.4, -2.2]
    upper: [0.8, 3.5, -1.0]

sensors:
  impact_grid: {lower: [-0.6, -0.6, -2.0], upper: [1.2, 2.6, 0.4], cell_size: 0.1}
  sound_gain_db: -17.7         # chute_633.yaml's (docs/validation/microphones.md)
  microphones:
    - name: mic_hood             # 1 m outside the impact plate
      position: [2.0, 0.0, -0.5]
    - name: mic_walkway          # beside the receiving belt, 1.5 m from the chute
      position: [-1.5, 1.5, -1.5]
