#!/usr/bin/env bash
# The seed reproduction's runs (issues 24 and 25, docs/reports/seed/, docs/validation/
# sound_633/): each CASE of the STUDY (a module of dem_twin/reproduce: chute_633, chute_1004,
# chute_886, hopper_1401, lime_moisture, roll_feeder, sound_633) with SEEDS independent feed
# seeds, JOBS runs at a time, with the study's run options ARGS. Each run's figures.json is
# kept in OUT/STUDY_runs/; the study's table is OUT/STUDY.md. On a GPU: DEVICE=cuda, and OUT
# a folder under the device's $OUT.
# WORLDS=1 (chute_1004, chute_886): each case's seeds as the worlds of one solver in one
# process (one launch steps them all; on a GPU far cheaper than a process a seed), JOBS cases at
# a time.
# Usage (from the repository root):
#   [DEVICE=cpu] [JOBS=2] [SEEDS="1 2 3"] [WORLDS=1] [ARGS="--duration 12.4"]
#   tools/reproduce.sh STUDY CASE...
# ARGS="--resume ..." (chute_886, not WORLDS): go on with the runs cut off in RUNS (a call's
# limit, a session's end) from their last part's checkpoint, to the same figures.
# The 633 designs at the seed's scale (lime 500 t/h, 12.4 s, figures after 4 s):
#   ARGS="--duration 12.4 --steady-after 4" tools/reproduce.sh chute_633 as_built option1 option2
set -euo pipefail
cd "$(dirname "$0")/.."
STUDY=$1
shift
DEVICE=${DEVICE:-cpu}
SEEDS=${SEEDS:-"1 2 3"}
JOBS=${JOBS:-2}
ARGS=${ARGS:-}
RUNS=${RUNS:-/tmp/reproduce_$STUDY}
OUT=${OUT:-docs/reports/seed}
PY=${PY:-.venv/bin/python}
export STUDY DEVICE ARGS RUNS PY OUT
mkdir -p "$RUNS" "$OUT/${STUDY}_runs"
keep() {  # a run's figures into its report folder: figures.json, or what a run cut off left
    # (run.json and its series so far, which the 886 report reads); nothing where it left none
    local files=() f
    if [ -f "$1/figures.json" ]; then files=("$1/figures.json"); else
        for f in run.json series.jsonl; do [ -f "$1/$f" ] && files+=("$1/$f"); done
    fi
    [ ${#files[@]} -gt 0 ] || { echo "$1: no figures" >&2; return 0; }
    mkdir -p "$2" && cp "${files[@]}" "$2/"
}
export -f keep
if [ -n "${WORLDS:-}" ]; then
    export SEEDS
    printf '%s\n' "$@" | xargs -P "$JOBS" -I{} bash -c '
        "$PY" -m "dem_twin.reproduce.$STUDY" run "$0" --seed $SEEDS --device "$DEVICE" $ARGS \
            --out "$RUNS/$0_seed{seed}" > "$RUNS/$0_worlds.log" 2>&1
        for seed in $SEEDS; do keep "$RUNS/$0_seed$seed" "$OUT/${STUDY}_runs/$0_seed$seed"; done
        grep "^{" "$RUNS/$0_worlds.log"' {}
    "$PY" -m "dem_twin.reproduce.$STUDY" report "$OUT/${STUDY}_runs"/*/ --out "$OUT/$STUDY.md"
    exit
fi
for seed in $SEEDS; do
    for case in "$@"; do echo "$case $seed"; done
done | xargs -P "$JOBS" -L 1 bash -c '
    run="$RUNS/$0_seed$1"
    echo "# $(date -u +%FT%TZ) on $DEVICE: $ARGS" >> "$run.log"  # a resumed run: appended
    "$PY" -m "dem_twin.reproduce.$STUDY" run "$0" --seed "$1" --device "$DEVICE" $ARGS \
        --out "$run" >> "$run.log" 2>&1
    keep "$run" "$OUT/${STUDY}_runs/$0_seed$1"
    tail -1 "$run.log"'
"$PY" -m "dem_twin.reproduce.$STUDY" report "$OUT/${STUDY}_runs"/*/ --out "$OUT/$STUDY.md"
