# How far the 633 chute's wear and sound move when the lime's moisture is known only to
# 1 wt % and its friction to 5 %: the as-built chute and option 2 at 2.5 wt %, 8 members each
# (each on its own feed seeds, moisture and friction drawn around the design's values).
# dem-twin sweep config/sweeps/chute_633_moisture_ensemble.yaml
name: chute_633_moisture_ensemble
duration: 7.0          # simulated s: the stream reaches belt 634 at 2.5 s, 490 t/h by 4 s
steady_after: 3.5      # figures (maps, levels, flows) cover 3.5-7 s
report_every: 0.5
device: auto           # a GPU per member where the Ray cluster has GPUs, else one CPU each
record: false
belt: belt_633
variants:
  design:
    as_built: ../scenes/chute_633.yaml
    option2: ../scenes/chute_633_option2.yaml
  moisture: [2.5]
ensemble:
  members: 8
  seed: 1
  perturb:
    moisture: 1.0      # wt % (clipped at 0)
    material:
      friction: 0.05   # relative
