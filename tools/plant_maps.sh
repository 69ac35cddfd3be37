#!/usr/bin/env bash
# The wear map and its pictures for every seed plant scene (issue 21): each scene run from
# empty for DURATION simulated seconds, the summary over the steady span after STEADY, into
# docs/reports/plants/<scene>/ (summary.json, energy_map.png, wear_map.png,
# unwrapped_*.png; patches.npz, the grids and csv files stay in the run folder RUNS).
# Usage: tools/plant_maps.sh [scene ...]   (default: every seed plant)
# Env: DEVICE (cpu), DURATION (4), STEADY (2), RUNS (/tmp/plant_runs), JOBS (2).
set -euo pipefail
cd "$(dirname "$0")/.."
DEVICE=${DEVICE:-cpu}
DURATION=${DURATION:-4}
STEADY=${STEADY:-2}
RUNS=${RUNS:-/tmp/plant_runs}
JOBS=${JOBS:-2}
BIN=${BIN:-.venv/bin/dem-twin}
SCENES=("$@")
[ ${#SCENES[@]} -gt 0 ] || SCENES=(chute_633 chute_633_option1 chute_633_option2 roll_feeder
    roll_feeder_deflectors chute_1004 hopper_1401 hopper_1401_2d chute_886)
one() {
    local s=$1 out="$RUNS/$1" dest="docs/reports/plants/$1"
    "$BIN" run "$s" --device "$DEVICE" --duration "$DURATION" --steady-after "$STEADY" \
        --report-every 0.25 --out "$out" > "$RUNS/$s.log" 2>&1
    mkdir -p "$dest"
    cp "$out"/summary.json "$out"/*.png "$dest"/
    tail -3 "$RUNS/$s.log"
}
export -f one
export DEVICE DURATION STEADY RUNS BIN
mkdir -p "$RUNS"
printf '%s\n' "${SCENES[@]}" | xargs -P "$JOBS" -I{} bash -c 'one {}'
