# A test scene for the node: 10 mm fines fed onto a 35 deg steel plate. Dry, they roll and
# slide off into the outlet downhill; wet, capillary bridges (to the plate and between
# particles) hold them. The liquid is four times as strong as water (0.3 N/m) so that its
# bridges matter at 10 mm, as water's do for fines a few mm across. Same physics switches as
# the demo scene (Hertz, constant-torque rolling, walls, capillary, impact grid), so the suite
# compiles one step kernel for both.
name: wet_plate
gravity: [0.0, 0.0, -9.81]
solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step_factor: 0.05
  characteristic_velocity: 2.0
  particle_capacity: 1500
  capillary_model: willett
materials:
  fines:
    density: 2400.0
    youngs_modulus: 1.0e7
    poisson_ratio: 0.25
    restitution: 0.2
    friction: 0.5
    rolling_friction: 0.3
    moisture: 0.0
  steel:
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.2
    friction: 0.5
    rolling_friction: 0.3
liquid:
  max_moisture: 10.0
  surface_tension: 0.3
planes:
  - name: plate
    point: [0.0, 0.0, 0.0]
    normal: [-0.5735764, 0.0, 0.8191520]   # 35 deg, downhill towards -x
    material: steel
feeders:
  - name: feed
    material: fines
    mass_flow: 0.5
    region: {lower: [-0.03, -0.1, 0.05], upper: [0.03, 0.1, 0.09]}
    size: {distribution: uniform, min: 0.009, max: 0.011}
    seed: 3
regions:                           # watched by the node's hold-up alarms
  - name: plate
    lower: [-0.2, -0.2, -0.1]
    upper: [0.2, 0.2, 0.2]
outlets:
  - name: downhill
    lower: [-1.0, -1.0, -1.0]
    upper: [-0.3, 1.0, 1.0]
sensors:
  impact_grid: {lower: [-0.2, -0.2, -0.2], upper: [0.4, 0.2, 0.2], cell_size: 0.05}
