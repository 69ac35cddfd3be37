# Materials library. Measurable properties come from the seed (Bridgeman 2010, Table 7 and
# section 5.3) where it gives them; the rest are engineering values, marked "guess". Sliding
# and rolling friction are calibrated by `dem-twin calibrate --material NAME --angle DEG`,
# which rewrites the friction keys and the `calibration` record of an entry.
# Young's moduli are reduced to 5e7 Pa, the usual DEM practice for a longer time step.
materials:
  iron_ore_pellets:
    target_angle_deg: 27.0       # seed Fig. 135 (measured heap)
    density: 3500.0              # guess: fired pellet particle density
    youngs_modulus: 5.0e+7
    poisson_ratio: 0.25
    restitution: 0.3             # guess
    moisture: 1.0                # wt %, seed 5.3
    size: {distribution: fixed, diameter: 0.01}   # seed 5.3 calibrated at 10 mm
    wall: {density: 7850.0, youngs_modulus: 5.0e+7, poisson_ratio: 0.3, restitution: 0.3,
           friction: 0.4}        # steel plate, particle-boundary friction 0.4 (seed 5.3)
  lime:
    target_angle_deg: 32.0       # seed Table 7, Fig. 136
    density: 2400.0              # seed Table 7
    youngs_modulus: 5.0e+7
    poisson_ratio: 0.25
    restitution: 0.3             # seed Table 7
    moisture: 5.0                # wt %, seed Table 7
    size: {distribution: normal, mean: 0.05, std: 0.01, min: 0.03, max: 0.07}  # Table 7
    wall: {density: 7850.0, youngs_modulus: 5.0e+7, poisson_ratio: 0.3, restitution: 0.3,
           friction: 0.5}
  coal:
    target_angle_deg: 41.0       # seed Fig. 137
    density: 1400.0              # guess: bituminous coal particle density
    youngs_modulus: 5.0e+7
    poisson_ratio: 0.3
    restitution: 0.3             # guess
    moisture: 10.0               # wt %, seed 5.3
    size: {distribution: fixed, diameter: 0.01}   # seed 5.3 calibrated at 10 mm
    wall: {density: 7850.0, youngs_modulus: 5.0e+7, poisson_ratio: 0.3, restitution: 0.3,
           friction: 0.6}
  sinter_fines:
    target_angle_deg: 36.0       # seed Table 7 (roll feeder / segregation plate)
    density: 4000.0              # seed Table 7
    youngs_modulus: 5.0e+7
    poisson_ratio: 0.25
    restitution: 0.1             # seed Table 7
    moisture: 4.0                # wt %, seed Table 7
    size: {distribution: normal, mean: 0.008, std: 0.002, min: 0.004, max: 0.012}  # Table 7
    wall: {density: 3900.0, youngs_modulus: 5.0e+7, poisson_ratio: 0.23, restitution: 0.1,
           friction: 0.4}        # alumina tiles of the segregation plate (seed lines 620-715)
