#!/usr/bin/env bash
# On a CUDA machine, from the repository root: the speed-against-error report for the 633
# head chute and the roll feeder (dem-twin bench speed-error), every run on this one card.
# The report (markdown, PNG, JSON) goes to $OUT (default ./gpu_out); the runs' files stay in
# /tmp/speed_error.
set -x
OUT=${OUT:-gpu_out}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total --format=csv | tee "$OUT/gpu.txt"
timeout ${SPEED_ERROR_TIMEOUT:-540} python3 -m dem_twin.bench speed-error \
    config/scenes/chute_633.yaml config/scenes/roll_feeder.yaml --device cuda \
    --duration ${DURATION:-8} --steady-after ${STEADY_AFTER:-4} --repose ${REPOSE:-600} \
    --out /tmp/speed_error 2>&1 | grep -v "^Module" | tee "$OUT/speed_error.log"
cp /tmp/speed_error/speed_error.md /tmp/speed_error/speed_error.png \
    /tmp/speed_error/speed_error.json "$OUT/" 2>/dev/null
ls -la "$OUT"
