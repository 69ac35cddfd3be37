# The sinter plant roll feeder and segregation plate (seed 1.5-1.6, 7.3, 8.4.2): raw mix
# from the hopper is drawn under the supply gates by the 1.2 m roll (up to 10 rpm) and thrown
# onto the 48 deg alumina-tiled segregation plate, then off its foot onto the sinter strand.
# Geometry: the plant CAD in meshes/roll_feeder/ (roll_feeder.step, one STL per part, made by
# tools/cad/roll_feeder.py; every dimension and its source in roll_feeder.md). The CAD spans
# the roll's 4 m; this scene simulates a 0.5 m slice of it between frictionless side walls,
# with coarse-grained parcels (notes below). The roll is an analytic rotating cylinder (the
# CAD's roll part is for reference), and the mix is taken off where it reaches the bed's
# surface on the strand (the strand's pallets, in the STEP, move at a few cm/s: their bed
# builds over minutes and is not simulated). The variant with two deflector plates extends
# this file: roll_feeder_deflectors.yaml.
name: roll_feeder
gravity: [0.0, 0.0, -9.81]

solver:
  contact_model: hertz
  rolling_model: constant_torque
  time_step: auto
  time_step_factor: 0.05
  characteristic_velocity: 7.0   # m/s: the fall from the roll to the plate's end
  particle_capacity: 12000

materials:
  fines:
    library: sinter_fines        # seed Table 7 (RF/SP): 35.69 +- 1.09 deg, target 36
  steel:
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.1
    friction: 0.4
    rolling_friction: 0.1
  alumina:                       # the plate's tiles; wear keys are guesses
    density: 3900.0
    youngs_modulus: 3.0e11
    poisson_ratio: 0.23
    restitution: 0.1
    friction: 0.4
    rolling_friction: 0.1
    hardness: 1.5e10             # Pa (alumina ~15 GPa)
    archard_coefficient: 1.0e-5  # guess
    finnie_coefficient: 1.0e-4   # guess (brittle tiles erode less by ductile cutting)
  slice_wall:                    # stands in for the rest of the 4 m roll: no friction
    density: 7850.0
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    restitution: 0.1
    friction: 0.0

liquid:
  # Coarse graining (parcels of 25 mm for 8 mm raw mix, 3.1x, below): a bridge's force grows
  # with the radius and a parcel's weight with its cube, so water's 0.0728 N/m would make the
  # parcels' cohesion against their weight (the granular Bond number) 9.77x weaker than the
  # fines'. Surface tension x 9.77 keeps the fines' Bond number (the rule of
  # dem_twin/bench/speed_error.py); the bridge volume follows the parcel's mass, so its reach
  # scales with the size too.
  surface_tension: 0.711         # N/m: 0.0728 x 9.77
  max_moisture: 10.0             # wt %: the wettest feed a study or the live input may ask

interactions:
  - materials: [fines, steel]
    friction: 0.4                # particle-wall, seed Table 7
  - materials: [fines, alumina]
    friction: 0.4                # seed Table 7
  - materials: [fines, slice_wall]
    friction: 0.0
    rolling_friction: 0.0

meshes:
  - name: hopper                 # back and front walls, rolled knuckles
    file: ../../meshes/roll_feeder/hopper.stl
    units: mm
    material: steel
  - name: supply_gates
    file: ../../meshes/roll_feeder/supply_gates.stl
    units: mm
    material: steel
  - name: end_cheeks             # at the roll's ends, outside this slice
    file: ../../meshes/roll_feeder/end_cheeks.stl
    units: mm
    material: steel
  - name: segregation_plate
    file: ../../meshes/roll_feeder/segregation_plate.stl
    units: mm
    material: alumina

planes:
  - {name: slice_left, point: [0.0, -0.25, 0.0], normal: [0.0, 1.0, 0.0], material: slice_wall}
  - {name: slice_right, point: [0.0, 0.25, 0.0], normal: [0.0, -1.0, 0.0], material: slice_wall}

cylinders:
  - name: roll
    material: steel
    centre: [0.0, 0.0, 0.0]
    axis: [0.0, 1.0, 0.0]        # positive rpm: the top of the roll moves towards +x
    radius: 0.6                  # 1.2 m diameter (seed)
    length: 0.5
    rpm: 6.0                     # operating speed (guess; the seed's maximum is 10 rpm)

feeders:
  - name: raw_mix
    material: fines
    # 100,000 t/week (seed 1.6) = 595 t/h over the 4 m roll: 74 t/h for the 0.5 m slice.
    mass_flow: 74.0
    region: {lower: [-0.3, -0.22, 0.75], upper: [0.2, 0.22, 1.2]}
    velocity: [0.0, 0.0, -1.0]
    # Parcels of 25 +- 5 mm stand for the 8 +- 2 mm raw mix (coarse graining, 3x): the same
    # mass flow in 30x fewer particles. Impact energy per tonne is preserved to first order,
    # cohesion (Bond number) by the liquid's scaled surface tension (above); the curtain's
    # thickness in particles is not.
    size: {distribution: normal, mean: 0.025, std: 0.005, min: 0.015, max: 0.035}
    seed: 3

outlets:
  - name: to_strand              # the bed's surface, 0.15 m below the plate's foot
    lower: [1.0, -1.0, -2.8]
    upper: [3.5, 1.0, -2.24]

sensors:
  impact_grid: {lower: [-0.8, -0.3, -2.3], upper: [1.8, 0.3, 1.4], cell_size: 0.05}
  microphones:
    - {name: mic_plate, position: [2.5, 0.0, -0.5]}  # guess: 1.5 m in front of the plate
