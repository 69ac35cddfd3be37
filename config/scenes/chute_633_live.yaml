# The 633 head chute at the live preset of the speed-against-error report
# (docs/reports/speed_error_cpu_long/speed_error.md, 2026-12-17): the lime's Young's modulus
# divided by 10 and a time-step factor of 0.1, 4.5x fewer steps a second than chute_633.yaml.
# Against the reference run (E x 100, time-step factor 0.025) over 17 s of steady flow:
# energy map 8.3 % (the reference against itself with another seed: 7.7 %), sound 0.27 dB,
# mass flow 0.0 %. For the live twin; design studies and wear figures of record use
# chute_633.yaml.
extends: chute_633.yaml
name: chute_633_live
solver:
  time_step_factor: 0.1
materials:
  lime:
    youngs_modulus: 5.0e6        # Pa: the library lime's 5.0e7 / 10
    accept_uncalibrated: >-
      the live preset trades repose for speed: at E / 10 and a time-step factor of 0.1 lime's
      plate heaps at the library's friction stand 2.8 +- 0.7 deg lower (28.77 +- 0.55 against
      31.57 +- 0.39 deg, 8 heaps each; each knob alone costs about 1 deg, within its error
      bar: BENCHMARKS.md, 2026-12-23), and no friction level reaches 32 deg at these settings
      (30.3 +- 0.5 at the highest level with twice the surface tension;
      docs/benchmarks/2026-12-23_h100_calibration/lime_live.log)
