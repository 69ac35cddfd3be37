"""``dem-twin bench speed-error``: throughput against error for the fidelity a scene runs at.

For each scene, a reference run at high fidelity (the bulk material's Young's modulus times
``--reference-stiffness``, time-step factor ``--reference-factor``) and runs that trade
fidelity for speed, each one knob or two away from the scene as shipped:

* time-step factor (a larger fraction of the Hertz collision time);
* stiffness reduction (the bulk material's Young's modulus divided);
* coarse graining: parcels ``c`` times larger (every feeder size), geometrically similar,
  with the liquid's surface tension times ``c^2`` so that the granular Bond number
  (bridge force over weight) is kept; density, moduli and friction unchanged;
* neighbour skin (a speed knob only: neighbour lists stay exact);
* the reference with another feeder seed: the noise floor, the error no fidelity can beat.

Every run covers the same simulated time and is judged over the same steady span. Against
the reference: relative L1 difference of the cumulative impact-energy map (``sum |E - E_ref|
/ sum E_ref`` over the grid cells), shift of the peak-energy cell [m], the largest sound
level difference over the microphones [dB], relative mass-flow difference, and (with
``--repose``) the angle of repose of the bulk material under the same knobs (a plate heap).
Throughput is simulated seconds per wall second, as a speed-up over the reference (all runs
on one device in one call).

Writes ``speed_error.md``, ``speed_error.png`` (speed-up against error, the Pareto front
marked), ``speed_error.json`` and each run's files into ``--out``. The live preset is the
fastest run within 10 % energy-map error, 1 dB and 5 % mass flow; the analysis preset the
fastest within 5 %, 0.5 dB and 2 %.
"""

import argparse
import copy
import json
import math
import shlex
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .helptext import first_paragraph

LIVE_LIMITS = {"energy_l1": 0.10, "sound_db": 1.0, "mass_flow": 0.05}
ANALYSIS_LIMITS = {"energy_l1": 0.05, "sound_db": 0.5, "mass_flow": 0.02}


@dataclass
class Variant:
    name: str
    knobs: dict = field(default_factory=dict)
    """factor: time-step factor; stiffness: multiplies the bulk Young's modulus; coarse:
    multiplies parcel sizes; skin: multiplies the neighbour skin; seed: added to feeder
    seeds."""

    def describe(self) -> str:
        labels = {
            "factor": "time-step factor {}",
            "stiffness": "E x {:g}",
            "coarse": "parcels x {:g}",
            "skin": "skin x {:g}",
            "seed": "feed seed +{}",
        }
        return ", ".join(labels[k].format(v) for k, v in self.knobs.items()) or "as shipped"


def default_variants(reference_stiffness: float, reference_factor: float) -> list[Variant]:
    ref = {"stiffness": reference_stiffness, "factor": reference_factor}
    return [
        Variant("reference", ref),
        Variant("noise floor", {**ref, "seed": 1}),
        Variant("as shipped"),
        Variant("dt x2", {"factor": 0.1}),
        Variant("dt x4", {"factor": 0.2}),
        Variant("E / 10", {"stiffness": 0.1}),
        Variant("E / 10, dt x2", {"stiffness": 0.1, "factor": 0.1}),
        Variant("coarse 1.5", {"coarse": 1.5}),
        Variant("coarse 2", {"coarse": 2.0}),
        Variant("coarse 1.5, dt x2", {"coarse": 1.5, "factor": 0.1}),
        Variant("skin x2", {"skin": 2.0}),
    ]


SIZE_KEYS = ("diameter", "min", "max", "mean", "std")


def apply_knobs(data: dict, knobs: dict, base) -> dict:
    """The scene dict ``data`` with the variant's knobs applied; ``base`` is the loaded
    scene (for the values the knobs scale: moduli, surface tension, skin)."""
    data = copy.deepcopy(data)
    solver = data.setdefault("solver", {})
    if "factor" in knobs:
        solver["time_step_factor"] = knobs["factor"]
    feeders = data.get("feeders") or []
    bulk = {base.materials[f.material].name for f in base.feeders}
    if "stiffness" in knobs:
        for m in base.materials:
            if m.name in bulk:
                data["materials"][m.name]["youngs_modulus"] = m.youngs_modulus * knobs["stiffness"]
    if "coarse" in knobs:
        c = knobs["coarse"]
        for f in feeders:
            size = f["size"]
            for key in SIZE_KEYS:
                if key in size:
                    size[key] = size[key] * c
            if "sizes" in size:
                size["sizes"] = [s * c for s in size["sizes"]]
        liquid = data.setdefault("liquid", {})
        liquid["surface_tension"] = base.liquid.surface_tension * c * c
    if "skin" in knobs:
        solver["skin"] = knobs["skin"] * base_skin(base)
    if "seed" in knobs:
        for f in feeders:
            f["seed"] = f.get("seed", 0) + knobs["seed"]
    return data


def base_skin(scene) -> float:
    """The skin [m] a scene runs with (its own, or the solver's automatic one)."""
    from .twin import Twin

    return Twin(scene, device="cpu").solver.options.skin


@dataclass
class RunResult:
    variant: Variant
    out: Path
    summary: dict
    wall_s: float
    steps: int
    dt: float
    particle_steps: float
    dt_capped: bool = False
    """The time step is the stability cap, shorter than the time-step factor asked for."""


def run_variant(data, variant, base, device, duration, steady_after, report_every, out):
    """One run: the scene with the variant's knobs, frames to a FileSink in ``out``."""
    from .scene import load_scene
    from .sinks.files import FileSink
    from .twin import Twin

    twin = Twin(load_scene(apply_knobs(data, variant.knobs, base)), device=device)
    twin.step(1)  # compile before timing
    sink = FileSink(out, steady_after)
    sink.open(twin.sink_meta())
    particle_steps, steps0 = 0.0, twin.solver.step_count
    times, maps = [], []
    start = time.perf_counter()
    for _ in twin.run_in_parts(duration, round(duration / report_every)):
        frame = twin.frame()
        # Particles in flight at the end of each part, times its steps (an estimate).
        steps, steps0 = twin.solver.step_count - steps0, twin.solver.step_count
        particle_steps += frame["diagnostics"]["particle_count"] * steps
        sink.write(frame)
        times.append(frame["time"])
        maps.append(np.array(frame["sensors"]["cumulative"]["impact_energy"], copy=True))
        print(
            f"  {twin.scene.name}: {variant.name}: {frame['time']:.1f} of {duration:g} s "
            f"simulated, {time.perf_counter() - start:.0f} s wall",
            flush=True,
        )
    wall = time.perf_counter() - start
    summary = sink.close()
    np.savez_compressed(out / FRAMES_FILE, time=np.asarray(times), energy=np.asarray(maps))
    capped = twin.scene.solver.time_step is None and twin.time_step_report.capped
    steps = twin.solver.step_count
    return RunResult(variant, out, summary, wall, steps, twin.dt, particle_steps, capped)


FRAMES_FILE = "energy_frames.npz"
"""Each frame's cumulative impact-energy map (time [s], energy [frames, cells] [J])."""


def _energy(run: RunResult) -> np.ndarray:
    return np.load(run.out / "grids.npz")["impact_energy"].astype(float)


def span_blocks(folder: Path, steady_after: float, block_s: float = 1.0) -> np.ndarray | None:
    """The energy map of the run in ``folder`` over its steady span, cut into consecutive
    blocks of about ``block_s`` [s] (whole frames): [blocks, cells] [J], scaled so that they
    sum to the whole span's map where the blocks leave its last frames out. None when the run
    kept no frames or its span holds fewer than two blocks."""
    path = Path(folder) / FRAMES_FILE
    if not path.exists():
        return None
    f = np.load(path)
    t, cum = f["time"], f["energy"].astype(float)
    first = int(np.searchsorted(t, steady_after + 1e-9)) - 1  # the span starts at this frame
    if first < 0:
        t, cum, first = np.r_[0.0, t], np.vstack([np.zeros_like(cum[:1]), cum]), 0
    t, cum = t[first:], cum[first:]
    if len(t) < 3:
        return None
    edges = np.arange(0, len(t), max(1, round(block_s / float(np.median(np.diff(t))))))
    blocks = np.diff(cum[edges], axis=0)
    if len(blocks) < 2:
        return None
    return blocks * ((t[-1] - t[0]) / (t[edges[-1]] - t[0]))


def noise_l1(
    folder: Path,
    ref_folder: Path,
    steady_after: float,
    block_s: float = 1.0,
    draws: int = 200,
    seed: int = 0,
) -> float:
    """The energy-map L1 that seed noise alone would give between the runs in ``folder`` and
    ``ref_folder``, by a block bootstrap: each run's span blocks drawn again with replacement
    stand for another realisation of its flow, whose map differs from its own by the noise
    (with the small-sample correction); the mean over ``draws`` of the two noises' L1
    difference, over the reference's total. Blocks must be longer than the flow's memory (a
    lump's path) and the flow steady over the span. NaN when either run has no blocks."""
    a = span_blocks(folder, steady_after, block_s)
    r = span_blocks(ref_folder, steady_after, block_s)
    if a is None or r is None or r.sum() <= 0:
        return math.nan
    rng = np.random.default_rng(seed)

    def noise(x: np.ndarray) -> np.ndarray:
        # sqrt(n / (n - 1)): a resample's variance is (n - 1) / n of the blocks' own.
        drawn = x[rng.integers(0, len(x), len(x))].sum(axis=0) - x.sum(axis=0)
        return drawn * math.sqrt(len(x) / (len(x) - 1))

    return float(np.mean([np.abs(noise(a) - noise(r)).sum() for _ in range(draws)]) / r.sum())


def compare(
    run: RunResult, ref: RunResult, steady_after: float | None = None, block_s: float = 1.0
) -> dict:
    """Errors of ``run`` against the reference, and its speed-up; with ``steady_after``,
    also the energy-map error seed noise alone would give (``noise_l1``)."""
    e, e_ref = _energy(run), _energy(ref)
    total = e_ref.sum()
    s, s_ref = run.summary, ref.summary
    shift = float(
        np.linalg.norm(np.subtract(s["peak_cell_centre_m"], s_ref["peak_cell_centre_m"]))
    )
    levels = s.get("sound_levels_dB", {})
    diffs = [
        abs(levels[n] - v)
        for n, v in s_ref.get("sound_levels_dB", {}).items()
        if v is not None and levels.get(n) is not None
    ]
    flow = sum(s["outlet_t_per_h"].values())
    flow_ref = sum(s_ref["outlet_t_per_h"].values())
    return {
        "energy_l1": float(np.abs(e - e_ref).sum() / total) if total > 0 else math.nan,
        "noise_l1": math.nan
        if steady_after is None
        else noise_l1(run.out, ref.out, steady_after, block_s),
        "peak_shift_m": shift,
        "sound_db": max(diffs) if diffs else math.nan,
        "mass_flow": abs(flow - flow_ref) / flow_ref if flow_ref > 0 else math.nan,
        "speed_up": ref.wall_s / run.wall_s,
        "real_time_factor": s["simulated_s"] / run.wall_s,
        "total_impact_energy_J": s["total_impact_energy_J"],
        "outlet_t_per_h": flow,
    }


def result_row(run: RunResult, ref: RunResult, steady_after: float, block_s: float) -> dict:
    """The report's row for ``run``: its knobs, step, wall time and errors."""
    return {
        "name": run.variant.name,
        "knobs": run.variant.describe()
        + (" (dt capped at 0.9 x the stability limit)" if run.dt_capped else ""),
        "dt_s": run.dt,
        "wall_s": run.wall_s,
        "particle_steps_per_s": run.particle_steps / run.wall_s,
        **compare(run, ref, steady_after, block_s),
    }


def repose_angle(
    data: dict, base, variant: Variant, device: str, particles: int, workdir: Path
) -> float:
    """Angle of repose [deg] of the scene's first fed material (sizes as its feeder gives
    them) on a plate heap, under the variant's material and time-step knobs."""
    from .calibration.heap import HeapSpec, build_heap

    feeder = base.feeders[0]
    m = base.materials[feeder.material]
    knobs = variant.knobs
    c = knobs.get("coarse", 1.0)
    wall = next(
        (base.materials[w.material] for w in base.walls if w.kind == "mesh"), base.materials[-1]
    )
    size = apply_knobs(data, knobs, base)["feeders"][0]["size"]
    material = {
        "density": m.density,
        "youngs_modulus": m.youngs_modulus * knobs.get("stiffness", 1.0),
        "poisson_ratio": m.poisson_ratio,
        "restitution": m.restitution,
        "friction": m.friction,
        "rolling_friction": m.rolling_friction,
        "moisture": m.moisture,
    }
    over = base.pair_overrides.get((m.name, wall.name)) or base.pair_overrides.get(
        (wall.name, m.name)
    )
    spec = HeapSpec(
        material=material,
        wall={
            "density": wall.density,
            "youngs_modulus": wall.youngs_modulus,
            "poisson_ratio": wall.poisson_ratio,
            "restitution": wall.restitution,
            "friction": wall.friction,
        },
        size=size,
        particle_wall={"friction": over.friction} if over and over.friction is not None else {},
        method="plate",
        particles=particles,
        solver={
            "time_step_factor": knobs.get("factor", base.solver.time_step_factor),
            "rolling_model": base.solver.rolling_model,
        },
        liquid={"surface_tension": base.liquid.surface_tension * c * c},
    )
    return build_heap(spec, workdir, device).fit.angle


def pareto(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point beats in both speed-up (higher) and error
    (lower), by increasing speed-up."""
    front = [
        k
        for k, (s, e) in enumerate(points)
        if not any(
            (s2 >= s and e2 <= e) and (s2 > s or e2 < e)
            for j, (s2, e2) in enumerate(points)
            if j != k
        )
    ]
    return sorted(front, key=lambda k: points[k][0])


def preset(rows: list[dict], limits: dict) -> dict | None:
    """The fastest run within ``limits`` (other than the reference and the noise floor)."""
    ok = [
        r
        for r in rows
        if r["name"] not in ("reference", "noise floor")
        and all(r[k] <= v for k, v in limits.items() if not math.isnan(r[k]))
    ]
    return max(ok, key=lambda r: r["speed_up"]) if ok else None


def resolution(rows: list[dict], span: float, limit: float = LIVE_LIMITS["energy_l1"]) -> dict:
    """Whether runs this long resolve an energy-map ``limit``: the noise floor (the
    reference against itself with another feeder seed) should be at most half of it. Seed
    noise in a time-averaged map falls as one over the square root of the averaged span, so
    the span that would bring the floor to half the limit is ``span (floor / (limit / 2))^2``.
    """
    floor = next((r["energy_l1"] for r in rows if r["name"] == "noise floor"), math.nan)
    if math.isnan(floor):
        return {"floor": floor, "resolved": None, "span_needed_s": math.nan}
    needed = span * (floor / (0.5 * limit)) ** 2
    return {"floor": floor, "resolved": floor <= 0.5 * limit, "span_needed_s": needed}


def plot(scene_rows: dict[str, list[dict]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), dpi=110)
    for name, rows in scene_rows.items():
        rows = [r for r in rows if r["name"] != "reference"]
        for ax, key, label in (
            (axes[0], "energy_l1", "impact-energy map error (relative L1) [%]"),
            (axes[1], "sound_db", "largest sound level difference [dB]"),
        ):
            pts = [(r["speed_up"], 100 * r[key] if key == "energy_l1" else r[key]) for r in rows]
            line = ax.scatter(*zip(*pts, strict=True), label=name)
            front = pareto(pts)
            ax.plot(
                [pts[k][0] for k in front],
                [pts[k][1] for k in front],
                "--",
                color=line.get_fc()[0],
            )
            for r, (x, y) in zip(rows, pts, strict=True):
                ax.annotate(
                    r["name"], (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points"
                )
            ax.set_xscale("log")
            ax.set_xlabel("speed-up over the reference run")
            ax.set_ylabel(label)
    axes[0].axhline(10, color="0.5", linewidth=0.8)
    axes[1].axhline(1, color="0.5", linewidth=0.8)
    axes[0].legend()
    fig.suptitle("Speed against error (dashed: Pareto front)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _fmt(v, spec):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def report(results: dict, meta: dict, out: Path) -> Path:
    lines = [
        "# Speed against error",
        "",
        f"Made with `{meta['command']}` on {meta['device']} ({meta['date']}). Each run "
        f"simulates {meta['duration']} s; errors cover {meta['steady_after']}-"
        f"{meta['duration']} s, against the reference run of the same scene.",
        "",
        "![speed against error](speed_error.png)",
        "",
    ]
    for scene, block in results.items():
        rows = block["rows"]
        lines += [
            f"## {scene}",
            "",
            "| run | knobs | dt [s] | wall [s] | speed-up | RTF | energy map L1 [%] | "
            "seed noise [%] | peak shift [m] | sound [dB] | mass flow [%] | repose [deg] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            lines.append(
                f"| {r['name']} | {r['knobs']} | {r['dt_s']:.3g} | {r['wall_s']:.1f} | "
                f"{r['speed_up']:.2f} | {r['real_time_factor']:.3f} | "
                f"{_fmt(100 * r['energy_l1'], '.1f')} | "
                f"{_fmt(100 * r.get('noise_l1', math.nan), '.1f')} | "
                f"{_fmt(r['peak_shift_m'], '.2f')} | "
                f"{_fmt(r['sound_db'], '.2f')} | {_fmt(100 * r['mass_flow'], '.1f')} | "
                f"{_fmt(r.get('repose_deg'), '.1f')} |"
            )
        res = block.get("resolution")
        if res and res["resolved"] is not None:
            lines.append("")
            predicted = rows[0].get("noise_l1", math.nan)
            lines.append(
                f"**Noise floor:** the reference with another feeder seed differs by "
                f"{100 * res['floor']:.1f} % in the energy map"
                + (
                    f" (the block bootstrap of the reference's own frames predicts "
                    f"{100 * predicted:.1f} %). "
                    if not math.isnan(predicted)
                    else ". "
                )
                + "Seed noise only adds to a run's cell-by-cell difference (in expectation "
                "|bias + noise| >= |bias| in every cell), so a run within a limit is within "
                "it. "
                + (
                    "The floor is under half the live limit: a run near the limit shows it."
                    if res["resolved"]
                    else "The floor is over half the live limit of "
                    f"{100 * LIVE_LIMITS['energy_l1']:.0f} %, so runs this long cannot tell a "
                    f"run near it from noise: about {res['span_needed_s']:.0f} s of averaged "
                    "span would bring the floor to half of it."
                )
            )
        for label, key in (("Live preset", "live"), ("Analysis preset", "analysis")):
            p = block[key]
            lines.append("")
            lines.append(
                f"**{label}:** {p['name']} ({p['knobs']}): {p['speed_up']:.1f}x the reference, "
                f"energy map {100 * p['energy_l1']:.1f} %, sound {p['sound_db']:.2f} dB, "
                f"real-time factor {p['real_time_factor']:.2f} on this device."
                if p
                else f"**{label}:** no run meets its limits."
            )
        lines.append("")
    lines += [
        "Limits: live preset energy map <= 10 %, sound <= 1 dB, mass flow <= 5 %; analysis "
        "preset <= 5 %, 0.5 dB, 2 %. The noise floor is the reference with another feeder "
        "seed: differences below it are not resolved by runs this long. Seed noise is the "
        "energy-map L1 that seed noise alone would give between a run and the reference "
        "(a block bootstrap of both runs' frames over the span): a run's error well above it "
        "is systematic.",
        "",
    ]
    path = out / "speed_error.md"
    path.write_text("\n".join(lines))
    return path


def run_folder(runs: Path, k: int, name: str) -> Path:
    """The files of the scene's ``k``-th run (variant ``name``) under ``runs``."""
    return runs / f"{k:02d}_{name.replace(' ', '_').replace('/', '')}"


def _run_job(path: Path, variant: Variant, device, duration, steady_after, every, folder):
    """One variant of the scene file ``path`` (a worker process's job)."""
    from .scene import load_scene
    from .scene.scene import scene_dict

    data, base = scene_dict(path), load_scene(path)
    return run_variant(data, variant, base, device, duration, steady_after, every, folder)


def run_all(path: Path, variants: list[Variant], args, out: Path, name: str) -> list[RunResult]:
    """Every variant's run, in order; ``args.jobs`` of them at once, each in a process of its
    own (the longest, the reference and the noise floor, first)."""
    jobs = [
        (
            path,
            v,
            args.device,
            args.duration,
            args.steady_after,
            args.report_every,
            run_folder(out / name, k, v.name),
        )
        for k, v in enumerate(variants)
    ]

    def done(r: RunResult) -> RunResult:
        print(
            f"{name}: {r.variant.name} ({r.variant.describe()}): {r.wall_s:.1f} s wall", flush=True
        )
        return r

    if args.jobs <= 1:
        return [done(_run_job(*job)) for job in jobs]
    with worker_pool(args.jobs) as pool:
        futures = [pool.submit(_run_job, *job) for job in jobs]
        return [done(f.result()) for f in futures]


def _end_with_parent() -> None:
    """In a worker: be sent SIGTERM when the parent process ends (Linux), so that a report
    killed mid-run leaves no runs going on."""
    import ctypes
    import signal
    import sys

    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def worker_pool(jobs: int):
    """``jobs`` fresh (spawned) worker processes, each ended with its parent."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("spawn")
    return ProcessPoolExecutor(jobs, mp_context=context, initializer=_end_with_parent)


def run_scene(path: Path, args, out: Path) -> dict:
    from .scene import load_scene
    from .scene.scene import scene_dict

    data = scene_dict(path)
    base = load_scene(path)
    variants = default_variants(args.reference_stiffness, args.reference_factor)
    if args.only:
        variants = [v for v in variants if v.name in ("reference", *args.only)]
    runs = run_all(path, variants, args, out, base.name)
    ref = runs[0]
    rows = []
    for r in runs:
        row = result_row(r, ref, args.steady_after, args.block)
        if args.repose:
            work = r.out / "heap"
            row["repose_deg"] = repose_angle(data, base, r.variant, args.device, args.repose, work)
        rows.append(row)
    if args.repose:
        for row in rows:
            row["repose_diff_deg"] = abs(row["repose_deg"] - rows[0]["repose_deg"])
    return {
        "rows": rows,
        "runs": str(out / base.name),
        "resolution": resolution(rows, args.duration - args.steady_after),
        "live": preset(rows, LIVE_LIMITS),
        "analysis": preset(rows, ANALYSIS_LIMITS),
    }


def rebuild(out: Path) -> None:
    """The report, plot and JSON again from ``out/speed_error.json``, with the presets and
    the noise-floor resolution recomputed from its rows, and each row's seed-noise estimate
    from its run's frames where the runs' folders are still there."""
    data = json.loads((out / "speed_error.json").read_text())
    meta = data.pop("meta")
    span = meta["duration"] - meta["steady_after"]
    for scene, block in data.items():
        rows = block["rows"]
        runs = Path(block.get("runs", out / scene))
        folders = [run_folder(runs, k, r["name"]) for k, r in enumerate(rows)]
        if all((f / FRAMES_FILE).exists() for f in folders):
            for folder, row in zip(folders, rows, strict=True):
                row["noise_l1"] = noise_l1(
                    folder, folders[0], meta["steady_after"], meta.get("block_s", 1.0)
                )
        block["resolution"] = resolution(rows, span)
        block["live"] = preset(rows, LIVE_LIMITS)
        block["analysis"] = preset(rows, ANALYSIS_LIMITS)
    write_outputs(data, meta, out)


def write_outputs(results: dict, meta: dict, out: Path) -> None:
    """``speed_error.png``, ``speed_error.md`` and ``speed_error.json`` in ``out``."""
    plot({k: v["rows"] for k, v in results.items()}, out / "speed_error.png")
    report(results, meta, out)
    (out / "speed_error.json").write_text(json.dumps({"meta": meta, **results}, indent=2))


def main(argv=None) -> int:
    import datetime
    import sys

    parser = argparse.ArgumentParser(
        prog="dem-twin bench speed-error", description=first_paragraph(__doc__)
    )
    parser.add_argument("scenes", nargs="*", help="scene files")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--duration", type=float, default=6.0, help="simulated s per run")
    parser.add_argument("--steady-after", type=float, default=3.0, help="errors after this [s]")
    parser.add_argument("--report-every", type=float, default=0.5, help="frame interval [s]")
    parser.add_argument("--reference-stiffness", type=float, default=100.0)
    parser.add_argument("--reference-factor", type=float, default=0.025)
    parser.add_argument("--only", nargs="*", help="run only these variants (and the reference)")
    parser.add_argument(
        "--repose", type=int, default=0, help="heap particles for the repose angle (0: none)"
    )
    parser.add_argument("--out", default="speed_error", help="output folder")
    parser.add_argument(
        "--block", type=float, default=1.0, help="batch-means block for the noise estimate [s]"
    )
    parser.add_argument(
        "--jobs", type=int, default=1, help="runs at once, a process each (at most the cores)"
    )
    parser.add_argument(
        "--rebuild",
        action="store_true",
        help="rewrite the report and plot from --out's speed_error.json (no runs)",
    )
    args = parser.parse_args(argv)
    out = Path(args.out)
    if args.rebuild:
        rebuild(out)
        return 0
    if not args.scenes:
        parser.error("give one or more scene files (or --rebuild)")
    out.mkdir(parents=True, exist_ok=True)
    import warp as wp

    dev = wp.get_device(args.device)
    meta = {
        "command": "dem-twin bench speed-error "
        + shlex.join(sys.argv[1:] if argv is None else argv),
        "device": dev.name if dev.is_cuda else "cpu (1 thread a run)",
        "jobs": args.jobs,
        "date": datetime.date.today().isoformat(),
        "duration": args.duration,
        "steady_after": args.steady_after,
        "block_s": args.block,
    }
    results = {}
    for scene in args.scenes:
        results[Path(scene).stem] = run_scene(Path(scene), args, out)
        # The report so far after each scene: a run cut short still leaves one.
        write_outputs(results, meta, out)
    print(f"wrote {out / 'speed_error.md'}")
    return 0
