#!/usr/bin/env bash
# On a CUDA machine, from the repository root: the core tests on the GPU; the dense-bed
# benchmark at 100k and 1M particles, and at 1M with the other contact layout and list kind
# (the ratios are their gains, measured in one call on one card); the live loop's real-time
# factor on the 633 chute at the scene's fidelity and at a coarser time step, with each
# kernel's device time per step.
# Results go to $OUT (default ./gpu_out). QUICK=1: without the layout run and the coarser
# live run.
set -x
OUT=${OUT:-gpu_out}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total,clocks.max.memory --format=csv | tee "$OUT/gpu.txt"
(time DEM_TWIN_TEST_DEVICE=cuda timeout 200 python3 -m pytest tests/core -q -p no:cacheprovider \
    -o addopts="--import-mode=importlib" 2>&1 | tail -15) 2>&1 | tee "$OUT/cuda_tests.txt"
bench() {
    timeout 80 python3 -m dem_twin.bench --device cuda --steps 1024 --settle 512 --skin 0.6 \
        "$@" >> "$OUT/bench.jsonl" 2>> "$OUT/bench.err"
}
bench -n 100000 1000000 --profile
bench -n 1000000 --lists half
[ -n "$QUICK" ] || bench -n 1000000 --layout entry
for factor in 0.05 ${QUICK:-0.15}; do
    [ "$factor" = 1 ] && continue
    timeout 45 python3 -m dem_twin.bench_live config/scenes/chute_633.yaml --device cuda \
        --fill 2 --wall 8 --profile --set solver.time_step_factor=$factor >> "$OUT/live.jsonl" \
        2>> "$OUT/live.err"
done
python3 - "$OUT" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
def results(name):  # the JSON lines (Warp's start-up banner goes to stdout too)
    path = out / name
    lines = path.read_text().splitlines() if path.exists() else []
    return [json.loads(line) for line in lines if line.startswith("{")]
for d in results("bench.jsonl"):
    print(d["device"], d["particles"], "entry-major" if d["entry_major"] else "particle-major",
          "half lists" if d["half_lists"] else "full lists",
          f"{d['ms_per_step']:.4f} ms/step", f"{d['particle_steps_per_s']:.3g} particle-steps/s",
          f"step kernel {d['step_kernel_GB_per_s']:.0f} GB/s (compulsory traffic)")
for d in results("live.jsonl"):
    print(d["scene"], d["overrides"], f"dt {d['dt_s']:.3g}", d["particles_active"], "particles",
          f"fast RTF {d['fast_real_time_factor']:.2f}", f"live RTF {d['live_real_time_factor']:.2f}")
PY
