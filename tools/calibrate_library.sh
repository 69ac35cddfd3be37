#!/usr/bin/env bash
# Calibrates the materials library's entries to their target angles on one device, in turn,
# each as `dem-twin calibrate` (trials of HEAPS plate heaps of PARTICLES particles side by side
# in one run), writing the library to $OUT/materials.yaml and each log to $OUT. (Entries run
# at once as separate processes on one GPU gained nothing: a run's wall time grows with its
# heaps, and three wet entries side by side finished no run in 520 s on an H100, 2026-12-23.) Runs per entry on an H100: about 50 s per 8 heaps of pellets (240k steps);
# coal 1.5 and the 8 mm fines 2.1 times the steps.
# BUDGET [s]: no calibration starts later than that, and each is cut off at the budget.
# Usage (from the repository root): DEVICE=cuda OUT=cal_out tools/calibrate_library.sh [ITEMS]
# ITEM: NAME:ANGLE[:EXTRA], EXTRA the calibrate options with commas for spaces
# (coal:41:--levels,0.7,0.8,0.9). A search cut off keeps its finished runs' heaps in
# $OUT/materials.yaml: copy it over config/materials.yaml and go on with --resume
# (fines_886:38:--resume,--tension-scale,2,--levels,0.644,--heaps,16).
OUT=${OUT:-calibrate_out}
DEVICE=${DEVICE:-cuda}
BUDGET=${BUDGET:-540}
mkdir -p "$OUT"
cp config/materials.yaml "$OUT/materials.yaml"
ENTRIES=${*:-"coal:41:--levels,0.7,0.8,0.9 sinter_fines:36:--levels,0.6,0.7,0.8 fines_886:38:--levels,0.6,0.8,1.0 lime_live:32:--time-step-factor=0.1"}
for item in $ENTRIES; do
    IFS=: read -r name angle extra <<< "$item"
    left=$((BUDGET - SECONDS))
    [ "$left" -gt 60 ] || { echo "$name: not started (budget)" | tee -a "$OUT/skipped.txt"; continue; }
    start=$SECONDS
    timeout "$left" python3 -m dem_twin.cli calibrate --material "$name" --angle "$angle" \
        --library "$OUT/materials.yaml" --device "$DEVICE" --heaps "${HEAPS:-8}" \
        --particles "${PARTICLES:-2000}" --max-heaps "${MAX_HEAPS:-64}" \
        --work "/tmp/calibrate/$name" ${extra//,/ } > "$OUT/$name.log" 2>&1
    echo "$name: exit $? after $((SECONDS - start)) s" | tee -a "$OUT/done.txt"
done
