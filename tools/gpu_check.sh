#!/usr/bin/env bash
# On a CUDA machine, from the repository root, in order of what needs a GPU most:
# 1. the wall-mesh size axis (100k particles against walls of 100, 10k and 100k triangles);
# 2. the core tests on the GPU (TESTS: other test paths);
# 3. graphs against plain launches on the demo scene (tools/graph_check.py);
# 4. the live loop's real-time factor on the 633 chute, split (the default), without the sound
#    model's terms (no microphones) and fused, at a coarser time step and at the live preset,
#    with each kernel's device time per step;
# 5. the dense-bed benchmark at 100k and 1M particles, fused and split, and split with
#    entry-major storage at 1M (the ratios are their gains, measured in one call on one card);
# 6. many worlds of the 633 chute against the chute alone (``bench worlds``), first of all
#    when WORLDS=1 (the core tests on the GPU include the worlds' own).
# NCU=1: only the step kernel of the live 633 chute under Nsight Compute (ncu_step.txt).
# TUNE=1: only the step kernels' launch settings (registers per thread, threads per block, the
# wall kernel; SolverOptions.step_max_registers, step_block_dim, wall_kernel) on the live 633
# chute, 64 worlds of it and the dense beds, after their check on CUDA
# (tests/core/test_split_step.py -k "launch or wall_kernel"); TUNE_PARTS picks the parts
# (check live worlds bed).
# BASE: a folder holding the previous code's dem_twin package; the live loop (and with TUNE=1
# each entry) then also runs with it, in the same call, for the ratio (BENCHMARKS.md's rule).
# Results go to $OUT (default ./gpu_out). QUICK=1: without the entry-major run. BUDGET: seconds
# after which the remaining parts are skipped (default 540, inside one device call's 600).
set -x
OUT=${OUT:-gpu_out}
# The benches run as "python3 -P -m": without -P, "-m" puts the working directory (this
# checkout) first on sys.path, ahead of PYTHONPATH, so a run "with BASE" ran this checkout's
# code (found 2026-12-25, eighteenth session: its two runs gave the same kernels). PYTHONPATH
# then decides: BASE first for the previous code, this checkout otherwise.
export PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$PWD"
BUDGET=${BUDGET:-540}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total,clocks.max.memory --format=csv | tee "$OUT/gpu.txt"
left() {  # true while the budget has at least $1 seconds left
    [ $((BUDGET - SECONDS)) -ge "$1" ] || { echo "skipped (budget): $*" >> "$OUT/skipped.txt"; false; }
}
live() {  # the 633 chute's live loop, each kernel's device time per step
    left 60 && timeout 60 python3 -P -m dem_twin.bench live \
        ${SCENE:-config/scenes/chute_633.yaml} --device cuda --fill 2 --wall ${LIVE_WALL:-5} \
        --profile "$@" >> "$OUT/${INTO:-live}.jsonl" 2>> "$OUT/errors.txt"
}
worlds() {  # WORLDS_COPIES worlds of the 633 chute, and the chute alone, in one run each
    left 150 && timeout 150 python3 -P -m dem_twin.bench worlds \
        ${SCENE:-config/scenes/chute_633.yaml} \
        --device cuda --copies ${WORLDS_COPIES:-1 8 64} --fill 1.5 --span 0.25 --profile "$@" \
        >> "$OUT/${INTO:-worlds}.jsonl" 2>> "$OUT/errors.txt"
}
bench() {
    left 80 && timeout 80 python3 -P -m dem_twin.bench --device cuda --steps 1024 --settle 512 \
        --skin 0.6 "$@" >> "$OUT/${INTO:-bench}.jsonl" 2>> "$OUT/errors.txt"
}
and_base() {  # "$@", then, with BASE, the same with the previous code (all into base.jsonl:
    # the device returns few files)
    "$@"
    [ -n "$BASE" ] && PYTHONPATH="$BASE:$PYTHONPATH" INTO=base "$@"
}
if [ -n "$NCU" ]; then  # only the step kernel of the live 633 chute under Nsight Compute
    # (issue 27: where its one thread's chain of work stalls), in steady flow, then stop. The
    # steps launch plainly (solver.graphs=false): ncu cannot profile the kernels of the step
    # graphs (2026-12-25, H100; the sections' figures: BENCHMARKS.md, sixteenth session).
    # The kernels are compiled with line information (wp.config.lineinfo, #line directives to
    # the Python source), and the report's source page is written as CSV beside it: by Python
    # line (ncu_source.csv; on 2026-12-25 it held the lines without their stall samples) and by
    # SASS instruction (ncu_sass.csv), the report itself for the GUI's source view.
    # NCU_SAMPLING: ncu's --sampling-interval (0: a sample every 2^5 cycles, the most).
    timeout "${NCU_TIMEOUT:-300}" ncu --target-processes all -k regex:_make_step \
        -s "${NCU_SKIP:-40000}" -c 1 --section SpeedOfLight --section LaunchStats \
        --section Occupancy --section WarpStateStats --section SchedulerStats \
        --section MemoryWorkloadAnalysis --section InstructionStats --section SourceCounters \
        --sampling-interval "${NCU_SAMPLING:-auto}" --import-source yes -o "$OUT/ncu_step" -f \
        python3 -c "import runpy, sys, warp
warp.config.lineinfo = True
sys.argv = ['dem_twin.bench', *sys.argv[1:]]
runpy.run_module('dem_twin.bench', run_name='__main__')" live \
        "${SCENE:-config/scenes/chute_633.yaml}" --device cuda --fill 2 --wall 1 \
        --set solver.graphs=false > "$OUT/ncu_run.txt" 2>&1
    ncu -i "$OUT/ncu_step.ncu-rep" > "$OUT/ncu_step.txt" 2>&1
    ncu -i "$OUT/ncu_step.ncu-rep" --page source --csv --print-source cuda \
        > "$OUT/ncu_source.csv" 2>&1
    ncu -i "$OUT/ncu_step.ncu-rep" --page source --csv --print-source sass \
        > "$OUT/ncu_sass.csv" 2>&1
    ncu -i "$OUT/ncu_step.ncu-rep" --page source --csv --print-source cuda,sass \
        > "$OUT/ncu_cuda_sass.csv" 2>&1
    # the step kernel's generated CUDA source, to read the SASS against
    find "$(python3 -c 'import warp; warp.init(); print(warp.config.kernel_cache_dir)' 2>/dev/null | tail -1)" ~/.cache/warp \
        -name '*_make_step*.cu' 2>/dev/null | head -4 | tar czf "$OUT/step_cu.tar.gz" -T -
    exit
fi
if [ -n "$TUNE" ]; then  # the launch settings, REGS:BLOCK (0: the default), then exit
    # TUNE_PARTS, in this order: check (that they leave the run unchanged: the split step's
    # particles bit for bit under a cap of 64 registers and blocks of 64, and with the wall
    # kernel; graph_check.py prints how far the demo's particles drift apart under them, on
    # CUDA informative only: float atomics' order), live (the 633 chute's live loop,
    # TUNE_LIVE), worlds (64 worlds of the chute, TUNE_WORLDS: REGS), bed (the dense beds,
    # TUNE_BED: N:REGS:BLOCK).
    parts=" ${TUNE_PARTS:-check live worlds bed} "
    if [[ $parts == *" check "* ]]; then
        # 120 s cut it after its first test on an H100 (2026-12-25): each variant compiles
        left 300 && DEM_TWIN_TEST_DEVICE=cuda timeout 300 python3 -m pytest -q \
            -p no:cacheprovider -o addopts="--import-mode=importlib" \
            tests/core/test_split_step.py -k "launch or wall_kernel" > "$OUT/cuda_tests.txt" 2>&1
        left 60 && timeout 60 python3 tools/graph_check.py --device cuda --set \
            solver.step_max_registers=64 solver.step_block_dim=64 > "$OUT/graph_check.txt" 2>&1
    fi
    # An entry's last field "w": the wall kernel on, "n": off (solver.wall_kernel; none: the
    # default, which the previous code's bed bench, before 2026-12-25's eighteenth session,
    # ran as off).
    LIVE_WALL=2
    [[ $parts == *" live "* ]] && for rb in ${TUNE_LIVE:-0:0 0:0:w 128:0 0:64 0:64:w 96:64}; do
        IFS=: read -r regs block wall <<< "$rb"
        [[ $rb =~ ^[0-9]+:[0-9]+(:[wn])?$ ]] ||
            { echo "TUNE_LIVE: $rb is not REGS:BLOCK[:w|:n]" >&2; exit 2; }
        set=()
        [ "$regs" != 0 ] && set+=(--set solver.step_max_registers=$regs)
        [ "$block" != 0 ] && set+=(--set solver.step_block_dim=$block)
        [ "$wall" = w ] && set+=(--set solver.wall_kernel=true)
        [ "$wall" = n ] && set+=(--set solver.wall_kernel=false)
        and_base live "${set[@]}"
    done
    [[ $parts == *" worlds "* ]] && for rw in ${TUNE_WORLDS:-0 0:w 128}; do
        IFS=: read -r regs wall <<< "$rw"
        [[ $rw =~ ^[0-9]+(:[wn])?$ ]] ||
            { echo "TUNE_WORLDS: $rw is not REGS[:w|:n]" >&2; exit 2; }
        set=()
        [ "$regs" != 0 ] && set+=(--set solver.step_max_registers=$regs)
        [ "$wall" = w ] && set+=(--set solver.wall_kernel=true)
        [ "$wall" = n ] && set+=(--set solver.wall_kernel=false)
        WORLDS_COPIES=64 and_base worlds "${set[@]}"
    done
    [[ $parts == *" bed "* ]] && for n_rb in ${TUNE_BED:-100000:0:0 100000:0:0:w 100000:128:0 \
            100000:96:0 100000:96:0:w 1000000:0:0 1000000:0:0:w 1000000:96:0}; do
        IFS=: read -r n regs block wall <<< "$n_rb"
        [[ $n_rb =~ ^[0-9]+:[0-9]+:[0-9]+(:[wn])?$ ]] ||
            { echo "TUNE_BED: $n_rb is not N:REGS:BLOCK[:w|:n]" >&2; exit 2; }
        set=()
        [ "$regs" != 0 ] && set+=(--max-registers "$regs")
        [ "$block" != 0 ] && set+=(--block-dim "$block")
        [ "$wall" = w ] && set+=(--wall-kernel)
        [ "$wall" = n ] && set+=(--wall-kernel off)
        and_base bench -n "$n" --profile "${set[@]}"
    done
    exit
fi
[ -n "$WORLDS" ] && worlds
# Worlds take the split step by a world's size (8 and 64 worlds split 1.78 and 1.44 times
# faster than fused, 2026-12-25, H100): the fused rows keep that ratio measured (by hand
# against the rows above: these have no run alone of their own).
[ -n "$WORLDS" ] && WORLDS_COPIES="8 64" worlds --set solver.split_step=false
[ -n "$WORLDS" ] && and_base live
bench -n 100000 --wall-triangles 100 10000 100000
(time DEM_TWIN_TEST_DEVICE=cuda timeout ${TEST_TIMEOUT:-240} python3 -m pytest ${TESTS:-tests/core} \
    -q -p no:cacheprovider -o addopts="--import-mode=importlib" 2>&1 | tail -30) 2>&1 \
    | tee "$OUT/cuda_tests.txt"
left 60 && timeout 60 python3 tools/graph_check.py --device cuda > "$OUT/graph_check.txt" 2>&1
[ -z "$WORLDS" ] && and_base live  # the default: split on CUDA at this size
live --set "sensors.microphones=[]"  # without the sound model's terms (their cost per step)
live --set solver.split_step=false
bench -n 100000 --split on --profile
bench -n 100000 --split off --profile
live --set solver.time_step_factor=0.1 --set "materials.lime.accept_uncalibrated=a timing run"
SCENE=config/scenes/chute_633_live.yaml live  # the speed-error report's live preset
bench -n 1000000 --profile
bench -n 1000000 --split on --profile
[ -n "$QUICK" ] || bench -n 1000000 --split on --layout entry
python3 - "$OUT" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
def results(name):  # the JSON lines (Warp's start-up banner goes to stdout too)
    path = out / name
    lines = path.read_text().splitlines() if path.exists() else []
    return [json.loads(line) for line in lines if line.startswith("{")]
for d in results("bench.jsonl"):
    print(d["device"], d["particles"], d.get("wall_triangles"), "wall triangles",
          "entry-major" if d["entry_major"] else "particle-major",
          "half lists" if d["half_lists"] else "full lists",
          "split step" if d.get("split_step") else "fused step",
          f"{d['ms_per_step']:.4f} ms/step", f"{d['particle_steps_per_s']:.3g} particle-steps/s",
          f"step kernel {d['step_kernel_GB_per_s']:.0f} GB/s (compulsory traffic)")
for d in results("worlds.jsonl"):
    print(d["device"], d["scene"], d["worlds"], "worlds", f"{d['particles_per_world']:.0f} particles each",
          f"RTF {d['real_time_factor_per_world']:.3f} each", f"{d['particle_steps_per_s']:.3g} particle-steps/s",
          f"gain {d.get('throughput_gain_over_alone', float('nan')):.2f} over alone",
          f"{d['ms_per_step']:.4f} ms/step")
for d in results("base.jsonl"):  # the previous code's runs (BASE): live loops, worlds, beds
    what = d.get("scene", f"bed of {d.get('particles')}")
    print("previous code:", what, d.get("overrides", ""),
          f"{d.get('fast_ms_per_step', d.get('ms_per_step')):.4f} ms/step")
for d in results("live.jsonl"):
    print(d["scene"], d["overrides"], f"dt {d['dt_s']:.3g}", d["particles_active"], "particles",
          "split step" if d.get("split_step") else "fused step",
          f"fast RTF {d['fast_real_time_factor']:.2f}", f"live RTF {d['live_real_time_factor']:.2f}",
          f"{d['fast_ms_per_step']:.4f} ms/step")
PY
