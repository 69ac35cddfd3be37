# The 633 head chute's three designs (as built, and the two curved-insert options of seed
# 8.4.1) under nine plant conditions: lime at 0, 2.5 and 5 wt % moisture (the scene's
# liquid.max_moisture is 5) and the 633 feed belt at 2.2, 2.6 (as shipped) and 3.0 m/s, at
# the shipped 500 t/h. 27 cases: dem-twin sweep config/sweeps/chute_633_designs.yaml
# The committed results are in docs/reports/sweep_633/ (how long it took, and on what, is in
# their sweep.md and in BENCHMARKS.md).
name: chute_633_designs
duration: 7.0          # simulated s: the stream reaches belt 634 at 2.5 s, 490 t/h by 4 s
steady_after: 3.5      # figures (maps, levels, flows) cover 3.5-7 s
report_every: 0.5
device: auto           # a GPU per case where the Ray cluster has GPUs, else one CPU each
record: true
belt: belt_633
variants:
  design:
    as_built: ../scenes/chute_633.yaml
    option1: ../scenes/chute_633_option1.yaml
    option2: ../scenes/chute_633_option2.yaml
  moisture: [0.0, 2.5, 5.0]
  belt_speed: [2.2, 2.6, 3.0]
