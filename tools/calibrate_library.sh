#!/usr/bin/env bash
# Calibrates the materials library's entries to their target angles on one device, each as
# `dem-twin calibrate` (trials of HEAPS plate heaps of PARTICLES particles side by side in one
# run), writing each log to $OUT. In turn (the default), every entry updates one library,
# $OUT/materials.yaml; with PARALLEL=1 all entries run at once as separate processes on the
# device (small heaps leave a GPU mostly idle), each into its own $OUT/NAME.materials.yaml.
# BUDGET [s]: no calibration starts later than that, and each is cut off at the budget.
# Usage (from the repository root): DEVICE=cuda OUT=cal_out tools/calibrate_library.sh [NAMES]
OUT=${OUT:-calibrate_out}
DEVICE=${DEVICE:-cuda}
BUDGET=${BUDGET:-540}
mkdir -p "$OUT"
cp config/materials.yaml "$OUT/materials.yaml"
ENTRIES=${*:-"lime_live:32:--time-step-factor=0.1 lime:32 iron_ore_pellets:27 coal:41 sinter_fines:36 fines_886:38"}
one() {  # name angle extra library
    local start=$SECONDS left=$((BUDGET - SECONDS))
    [ "$left" -gt 60 ] || { echo "$1: not started (budget)" | tee -a "$OUT/skipped.txt"; return; }
    timeout "$left" python3 -m dem_twin.cli calibrate --material "$1" --angle "$2" \
        --library "$4" --device "$DEVICE" --heaps "${HEAPS:-8}" \
        --particles "${PARTICLES:-2000}" --max-heaps "${MAX_HEAPS:-64}" \
        --work "/tmp/calibrate/$1" $3 > "$OUT/$1.log" 2>&1
    echo "$1: exit $? after $((SECONDS - start)) s" | tee -a "$OUT/done.txt"
}
for item in $ENTRIES; do
    IFS=: read -r name angle extra <<< "$item"
    if [ "${PARALLEL:-0}" = 1 ]; then
        cp config/materials.yaml "$OUT/$name.materials.yaml"
        one "$name" "$angle" "$extra" "$OUT/$name.materials.yaml" &
    else
        one "$name" "$angle" "$extra" "$OUT/materials.yaml"
    fi
done
wait
