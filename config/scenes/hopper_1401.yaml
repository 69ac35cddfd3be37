# The 1401 raw material feed hopper at the GCI stockyard (seed 3.4, 4.5.2) as the plant ran
# it: a mobile conveyor crossing over the 1401 belt's centre line drops coal at ~500 t/h into
# the square hopper with 45 deg walls, fitted with the 1.5 m radius curved chute insert whose
# sides fit those walls and whose foot leaves a 0.61 m exit, onto the 1401 belt. The seed's
# trial blocked almost at once: the coal spread across the hopper onto its side walls and
# congested where they meet the insert (seed 1778). Geometry: the plant CAD in
# meshes/hopper_1401/ (hopper_1401.step, one STL per part, made by tools/cad/hopper_1401.py;
# every dimension and its source, the feed's orientation among the guesses, in
# hopper_1401.md). Both belts' troughed carry sides are belt meshes; the mobile conveyor's
# head pulley is an analytic cylinder (the CAD's pulley is for reference). The 2D design the
# insert came from, a slice of the same CAD: hopper_1401_2d.yaml.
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

liquid:
  # Coarse graining (lumps of 50 mm for the 10 mm heaps coal is calibrated on, 5x): a bridge's
  # force grows with the radius and a lump's weight with its cube, so water's 0.0728 N/m would
  # make the lumps' cohesion against their weight (the granular Bond number) 25x weaker than
  # the calibration's. Surface tension x 5^2 keeps it (the rule of the other wet scenes,
  # checked at load: dem_twin/scene/materials.py check_cohesion).
  surface_tension: 1.82          # N/m: 0.0728 x 25

interactions:
  - materials: [coal, steel]
    friction: 0.6                # seed 5.3

meshes:
  - name: hopper
    file: ../../meshes/hopper_1401/hopper.stl
    units: mm
    material: steel
  - name: curved_insert          # the 1.5 m curve and the roof over the pocket behind it
    file: ../../meshes/hopper_1401/curved_insert.stl
    units: mm
    material: steel
  - name: skirts
    file: ../../meshes/hopper_1401/skirts.stl
    units: mm
    material: steel
  - name: end_plate
    file: ../../meshes/hopper_1401/end_plate.stl
    units: mm
    material: steel

belts:
  - name: mobile_conveyor        # along +y over the 1401's centre line, rising at 12 deg
    file: ../../meshes/hopper_1401/mobile_conveyor.stl
    units: mm
    material: rubber
    direction: [0.0, 0.9781476, 0.2079117]
    speed: 2.5                   # guess
  - name: belt_1401              # 1.2 m, 3-roll 35 deg troughing
    file: ../../meshes/hopper_1401/belt_1401.stl
    units: mm
    material: rubber
    direction: [1.0, 0.0, 0.0]
    speed: 2.0                   # guess

cylinders:
  - name: mobile_head_pulley
    material: rubber
    centre: [-0.6, 0.0, 3.1]
    axis: [-1.0, 0.0, 0.0]       # its top moves towards +y with the belt
    radius: 0.3
    length: 1.1
    follow_belt: mobile_conveyor

feeders:
  - name: stockyard_coal
    material: coal
    mass_flow: 500.0             # t/h (seed 3.4.7.1)
    # Over the mobile conveyor's trough 1.5-2.9 m behind its head, above the wings.
    region: {lower: [-0.9, -2.9, 3.2], upper: [-0.3, -1.5, 3.5]}
    on_belt: mobile_conveyor
    # "A broad size distribution" (seed 3.4): lumps of 30-70 mm (guess; fines left out).
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}
    seed: 5

outlets:
  - name: belt_1401_out
    lower: [3.0, -1.0, -0.5]
    upper: [4.0, 1.0, 1.0]

sensors:
  impact_grid: {lower: [-1.6, -1.6, -0.1], upper: [3.0, 1.6, 3.6], cell_size: 0.1}
  microphones:
    - {name: mic_1401, position: [2.5, 1.5, 1.5]}  # guess
