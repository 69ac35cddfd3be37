#!/usr/bin/env bash
# On a CUDA machine, from the repository root: the core tests on the GPU, then the dense-bed
# benchmark at 1M particles with each contact layout (the ratio is the layout's gain, measured
# in one call on one card). Results go to $OUT (default ./gpu_out).
set -x
OUT=${OUT:-gpu_out}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total --format=csv
(time DEM_TWIN_TEST_DEVICE=cuda python3 -m pytest tests/core -q -p no:cacheprovider \
    -o addopts="--import-mode=importlib" 2>&1 | tail -15) 2>&1 | tee "$OUT/cuda_tests.txt"
for layout in entry particle; do
    python3 -m dem_twin.bench --device cuda -n 100000 1000000 --steps 1000 --settle 500 \
        --skin 0.6 --layout $layout --profile >> "$OUT/bench.jsonl" 2>> "$OUT/bench.err"
done
python3 - "$OUT/bench.jsonl" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    d = json.loads(line)
    print(d["device"], d["particles"], "entry-major" if d["entry_major"] else "particle-major",
          f"{d['ms_per_step']:.4f} ms/step", f"{d['particle_steps_per_s']:.3g} particle-steps/s")
PY
