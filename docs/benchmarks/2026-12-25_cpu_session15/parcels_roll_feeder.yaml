# Plate heaps of the roll feeder's 25 mm parcels as roll_feeder.yaml runs them (sinter_fines
# at its calibrated friction, level 0.9; the liquid x 9.77 = 3.125^2, 0.711 N/m, at the
# calibration's 4 wt %): dem-twin calibrate --library on this file (BENCHMARKS.md,
# 2026-12-25, fifteenth session).
materials:
  sinter_fines_parcels_rf_cpu:
    target_angle_deg: 36.0
    density: 4000.0
    youngs_modulus: 50000000.0
    poisson_ratio: 0.25
    restitution: 0.1
    moisture: 4.0
    size:
      distribution: normal
      mean: 0.025
      std: 0.005
      min: 0.015
      max: 0.035
    wall:
      density: 3900.0
      youngs_modulus: 50000000.0
      poisson_ratio: 0.23
      restitution: 0.1
      friction: 0.4
    friction: 0.82
    rolling_friction: 0.272
    wall_friction: 1.0
    surface_tension_scale: 9.77
    sources:
      target_angle_deg: seed Table 7 (roll feeder / segregation plate)
      density: seed Table 7
      moisture: seed Table 7
      size: seed Table 7 (0.008 +- 0.002 m)
      restitution: seed Table 7
      wall: alumina tiles of the segregation plate (seed lines 620-715)
      youngs_modulus: reduced to 5e7 Pa (DEM practice)
    notes: roll_feeder.yaml parcels (3.125x the fines), liquid x 9.77
    calibration:
      target_angle_deg: 36.0
      measured_angle_deg: 38.26
      standard_error_deg: 0.87
      heap_spread_deg: 2.46
      interval95_deg: 2.05
      tolerance_deg: 1.5
      resolved: false
      heaps: 8
      heaps_built: 8
      calibrated_for:
        rolling_model: constant_torque
        contact_model: hertz
        time_step_factor: 0.05
        tangential_damping: true
        tangential_model: mindlin
        youngs_modulus: 50000000.0
      method: plate heaps (independent feeds), both flanks fitted over all azimuths
      particles: 2000
      device: cpu
      trials:
      - level: 0.9
        tension_scale: 9.77
        heaps: 8
        mean_deg: 38.26
        standard_error_deg: 0.87
        spread_deg: 2.46
        angles_deg:
        - 38.19
        - 38.58
        - 39.56
        - 43.46
        - 35.8
        - 36.03
        - 36.84
        - 37.6
        seeds:
        - 1
        - 2
        - 3
        - 4
        - 5
        - 6
        - 7
        - 8
        wall_s: 2558.2
      date: '2026-12-25'
