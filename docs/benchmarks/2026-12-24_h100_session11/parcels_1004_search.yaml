note: 'The 1004 chute''s 30 mm parcels of sinter fines (chute_1004.yaml sizes, tension
  x 14.0625): dem-twin calibrate --material sinter_fines_parcels --angle 36 on a library
  copy: the H100 search at 0.5 and 0.7, then --resume on the CPU at 0.625 (2 workers),
  which added 8 heaps at 0.7; stopped at the session''s end (BENCHMARKS.md, 2026-12-24,
  eleventh session).'
sinter_fines_parcels:
  target_angle_deg: 36.0
  density: 4000.0
  youngs_modulus: 50000000.0
  poisson_ratio: 0.25
  restitution: 0.1
  moisture: 4.0
  size:
    distribution: normal
    mean: 0.03
    std: 0.005
    min: 0.02
    max: 0.04
  wall:
    density: 3900.0
    youngs_modulus: 50000000.0
    poisson_ratio: 0.23
    restitution: 0.1
    friction: 0.4
  surface_tension_scale: 14.0625
  sources:
    target_angle_deg: seed Table 7 (roll feeder / segregation plate)
    density: seed Table 7
    moisture: seed Table 7
    size: seed Table 7 (0.008 +- 0.002 m)
    restitution: seed Table 7
    wall: alumina tiles of the segregation plate (seed lines 620-715)
    youngs_modulus: reduced to 5e7 Pa (DEM practice)
  friction: 0.6
  rolling_friction: 0.195
  wall_friction: 0.75
  calibration:
    target_angle_deg: 36.0
    measured_angle_deg: 37.47
    standard_error_deg: 0.44
    heap_spread_deg: 1.24
    interval95_deg: 1.04
    tolerance_deg: 1.5
    resolved: false
    heaps: 8
    heaps_built: 32
    calibrated_for:
      rolling_model: constant_torque
      contact_model: hertz
      time_step_factor: 0.05
      tangential_damping: true
      tangential_model: mindlin
      youngs_modulus: 50000000.0
    method: plate heaps (independent feeds), both flanks fitted over all azimuths
    particles: 2000
    device: cuda, cpu
    trials:
    - level: 0.5
      tension_scale: 14.0625
      heaps: 8
      mean_deg: 33.49
      standard_error_deg: 0.83
      spread_deg: 2.35
      angles_deg:
      - 35.46
      - 29.94
      - 34.76
      - 32.49
      - 36.18
      - 34.65
      - 30.25
      - 34.19
      seeds:
      - 1
      - 2
      - 3
      - 4
      - 5
      - 6
      - 7
      - 8
      wall_s: 87.2
    - level: 0.7
      tension_scale: 14.0625
      heaps: 16
      mean_deg: 37.79
      standard_error_deg: 0.4
      spread_deg: 1.61
      angles_deg:
      - 35.1
      - 39.58
      - 36.9
      - 38.86
      - 36.19
      - 40.52
      - 37.04
      - 35.72
      - 40.7
      - 37.01
      - 38.43
      - 38.45
      - 37.6
      - 37.54
      - 36.71
      - 38.27
      seeds:
      - 9
      - 10
      - 11
      - 12
      - 13
      - 14
      - 15
      - 16
      - 25
      - 26
      - 27
      - 28
      - 29
      - 30
      - 31
      - 32
      wall_s: 1169.1
    - level: 0.625
      tension_scale: 14.0625
      heaps: 8
      mean_deg: 37.47
      standard_error_deg: 0.44
      spread_deg: 1.24
      angles_deg:
      - 38.76
      - 36.77
      - 38.07
      - 37.54
      - 34.82
      - 38.4
      - 38.09
      - 37.29
      seeds:
      - 17
      - 18
      - 19
      - 20
      - 21
      - 22
      - 23
      - 24
      wall_s: 857.7
    date: '2026-12-24'
