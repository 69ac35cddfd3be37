"""The command line every seed study shares: ``run CASE --seed N ... --out DIR`` runs one case
with one feed seed and writes its figures.json; ``report RUNS... --out FILE`` writes the
study's table over its runs."""

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..helptext import first_paragraph
from ..offline import ResumeError


def study_main(
    argv,
    module: str,
    doc: str,
    cases,
    options: dict[str, tuple[float, str]],
    run: Callable[..., dict] | None,
    keys: tuple[str, ...],
    write_report: Callable[[list[dict]], str],
    load: Callable[[Path], dict] | None = None,
    prepare: Callable[..., "Prepared"] | None = None,
    resumable: bool = False,
) -> int:
    """Parse ``argv`` for the study ``module`` and do what it asks. ``options``: the run's
    numeric options, flag to (default, help), passed to ``run`` by name with ``case``,
    ``seed``, ``device`` and ``out``; ``keys``: the figures a finished run prints; ``load``:
    a run folder's figures for the report (default: its figures.json); ``prepare``: instead
    of ``run`` (None), takes what it takes and returns the run ready to go (``Prepared``), for
    a study whose seeds can run as the worlds of one solver (``--seed`` with several seeds);
    ``resumable``: ``prepare`` takes ``resume`` and checkpoints its runs (``--resume`` goes on
    with a run cut off)."""
    parser = argparse.ArgumentParser(prog=f"python -m {module}", description=first_paragraph(doc))
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="one case with one feed seed (or several, as worlds)")
    r.add_argument("case", choices=sorted(cases))
    worlds = "; several run as the worlds of one solver" if prepare else ""
    r.add_argument("--seed", type=int, nargs="+", default=[1], help=f"feed seed{worlds}")
    for flag, (default, text) in options.items():
        r.add_argument(flag, type=float, default=default, help=text)
    r.add_argument("--device", default="cpu")
    r.add_argument("--out", required=True, help="the run's folder ({seed} for several seeds)")
    if resumable:
        r.add_argument(
            "--resume",
            action="store_true",
            help="go on with the run cut off in --out from its last part (its checkpoint)",
        )
    rep = sub.add_parser("report", help="the cases over their seeds, as markdown")
    rep.add_argument("runs", nargs="+", help="run folders (each with figures.json)")
    rep.add_argument("--out", required=True, help="markdown file")
    args = parser.parse_args(argv)
    if args.command == "run":
        named = {k: getattr(args, k) for k in (f.lstrip("-").replace("-", "_") for f in options)}
        if len(args.seed) > 1 and prepare is None:
            parser.error("this study runs one feed seed a process: give one --seed")
        if len(args.seed) > 1 and "{seed}" not in args.out:
            parser.error("--out must hold {seed} where several seeds run as worlds")
        if len(set(args.seed)) < len(args.seed):
            parser.error(f"--seed {' '.join(map(str, args.seed))}: a seed given twice")
        if resumable:
            if args.resume and len(args.seed) > 1:
                parser.error("--resume: a run goes on alone (worlds keep no checkpoint)")
            named["resume"] = args.resume
        outs = [Path(args.out.replace("{seed}", str(seed))) for seed in args.seed]
        for out in outs:
            out.mkdir(parents=True, exist_ok=True)
        if prepare is None:
            results = [run(args.case, args.seed[0], device=args.device, out=outs[0], **named)]
        else:
            try:
                runs = [
                    prepare(args.case, seed, device=args.device, out=out, **named)
                    for seed, out in zip(args.seed, outs, strict=True)
                ]
                results = run_prepared(runs, args.device)
            except ResumeError as exc:
                print(f"{parser.prog}: {exc}", file=sys.stderr)
                return 2
        for result in results:
            print(json.dumps({k: result[k] for k in ("seed", "wall_s", *keys)}))
        return 0
    load = load or (lambda folder: json.loads((folder / "figures.json").read_text()))
    runs = [load(Path(p)) for p in args.runs]
    Path(args.out).write_text(write_report(runs))
    return 0


@dataclass
class Prepared:
    """One feed seed's run of a study, ready to go alone or as a world of a batch."""

    scene: object
    """The ``Scene`` to run."""
    path: Path
    """Its scene file (the recordings name it)."""
    out: Path
    """The run's folder."""
    duration: float
    steady_after: float
    every: float
    """Simulated seconds per part [s]."""
    on_part: Callable[[object], None] | None
    """Called with the run's twin after each part (the study's sampler)."""
    finish: Callable[[dict, float], dict]
    """From ``run_offline``'s summary and the wall clock's start (``time.perf_counter``):
    the run's figures, written to its folder."""
    checkpoint: Path | None = None
    """Where a run alone keeps its last part (``Twin.save_checkpoint``), deleted once its
    figures are written; None: no checkpoint."""
    resume: bool = False
    """Go on from ``checkpoint`` (a run cut off), to the run's end."""
    checkpoint_every: float = 30.0
    """Wall seconds at least between two checkpoints (``run_offline``): on a GPU a plant
    study's part takes seconds and its checkpoint hundreds of MB."""


def run_prepared(runs: list[Prepared], device: str) -> list[dict]:
    """``runs`` as one twin (one run) or as the worlds of one solver (several: they share the
    solver's options and time, as one case's feed seeds do; each world's figures equal its
    run alone bit for bit on the CPU, and the wall time is the batch's); returns each run's
    figures."""
    from ..offline import run_offline, run_worlds_offline
    from ..worlds import Worlds

    first = runs[0]
    if len(runs) == 1:
        twin = _twin(first, device)
        start = time.perf_counter()
        summaries = [
            run_offline(twin, first.path, first.duration, device, first.every, first.out,
                        first.steady_after, progress=log_progress, on_part=first.on_part,
                        checkpoint=first.checkpoint, resume=first.resume,
                        checkpoint_every=first.checkpoint_every)
        ]  # fmt: skip
        start -= summaries[0].get("wall_before_s", 0.0)  # a run resumed: its earlier pieces'
    elif any(r.resume for r in runs):
        raise ResumeError("a run goes on alone: worlds keep no checkpoint")
    else:
        worlds = Worlds([r.scene for r in runs], device)
        start = time.perf_counter()
        summaries = run_worlds_offline(
            worlds, [r.path for r in runs], first.duration, device, first.every,
            [r.out for r in runs], first.steady_after, [None] * len(runs),
            progress=log_progress, on_parts=[r.on_part for r in runs],
        )  # fmt: skip
    results = [r.finish(summary, start) for r, summary in zip(runs, summaries, strict=True)]
    for r in runs:
        if r.checkpoint is not None:
            r.checkpoint.unlink(missing_ok=True)  # the run's figures are out: nothing to resume
    return results


def _twin(run: Prepared, device: str):
    """The twin of a run alone: new, or from its checkpoint where it resumes."""
    from ..core.state import CheckpointError
    from ..twin import Twin

    if not run.resume:
        if run.checkpoint is not None:
            run.checkpoint.unlink(missing_ok=True)  # an earlier run's, cut off
        return Twin(run.scene, device=device)
    if run.checkpoint is None or not run.checkpoint.exists():
        raise ResumeError(f"{run.out}: no checkpoint to go on from (the run ended, or "
                           "stopped before its first)")  # fmt: skip
    try:
        return Twin(run.scene, device=device, checkpoint=run.checkpoint)
    except CheckpointError as exc:
        raise ResumeError(f"{exc}: not this case and seed's run") from None


def log_progress(line: str) -> None:
    """A run's progress line (``run_offline``'s, one a part) to stderr: the run's log shows
    how far a run got and at what pace, also when it is cut off; stdout ends with its
    figures."""
    print(line, file=sys.stderr, flush=True)


def run_record(seed: int, device: str, duration: float, steady_after: float, start: float):
    """The keys every study's figures.json opens with: the feed seed, the device, the span
    simulated and the one its figures cover [s], and the wall time since ``start``
    (``time.perf_counter``) [s]."""
    return {
        "seed": seed,
        "device": device,
        "duration_s": duration,
        "steady_after_s": steady_after,
        "wall_s": time.perf_counter() - start,
    }


def seeded_scene(path, seed: int, moisture: dict[str, float] | None = None):
    """The scene at ``path`` with every feeder on feed seed ``seed`` and each material named
    in ``moisture`` at its moisture [wt %] (the liquid's ``max_moisture`` raised to fit)."""
    from dataclasses import replace

    from ..scene import load_scene

    scene = load_scene(Path(path))
    scene.feeders = [replace(f, seed=seed) for f in scene.feeders]
    if moisture:
        scene.materials = [
            replace(m, moisture=moisture[m.name]) if m.name in moisture else m
            for m in scene.materials
        ]
        wettest = max(moisture.values())
        if wettest > scene.liquid.max_moisture:
            scene.liquid = replace(scene.liquid, max_moisture=wettest)
    return scene


def scaled_parcels(scene, scale: float):
    """``scene`` with every feeder's parcels ``scale`` times their size, the particle capacity
    divided by ``scale``^3 (as many more parcels for the same mass), the liquid's surface
    tension times ``scale``^2, which keeps the granular Bond number the scene's parcels hold
    (a bridge's force grows with the radius, a parcel's weight with its cube), and the
    particle-particle impact energy threshold times ``scale``^3 (a parcel's energy at the same
    speed). Feeders only: a skin given in metres, explicit particles and the scene's source
    dict (``scene.data``) stay as they were (the shipped plant scenes set none of the first
    two)."""
    from dataclasses import replace

    def sized(d):
        lengths = {k: getattr(d, k) * scale for k in ("minimum", "maximum", "mean", "std")}
        return replace(d, **lengths, sizes=tuple(s * scale for s in d.sizes))

    scene.feeders = [replace(f, sizes=sized(f.sizes)) for f in scene.feeders]
    capacity = scene.solver.particle_capacity
    if capacity is not None:
        scene.solver = replace(scene.solver, particle_capacity=math.ceil(capacity / scale**3))
    scene.liquid = replace(scene.liquid, surface_tension=scene.liquid.surface_tension * scale**2)
    if scene.grid is not None:
        scene.grid = replace(scene.grid, pp_threshold=scene.grid.pp_threshold * scale**3)
    return scene


def run_figures(run: dict, scene) -> dict:
    """A file sink summary's (``run_offline(...)["run"]``) figures every plant study reports:
    impact energy by wall and on the chute's own (mesh) walls, the peak patch, the wear hot
    spot, the microphones, the outlets and the anomalies."""
    walls = {w: v["impact_energy_J"] for w, v in run["walls"].items()}
    chute = [w.name for w in scene.walls if w.kind == "mesh"]
    return {
        "wall_impact_energy_J": walls,
        "chute_impact_energy_J": float(sum(walls[w] for w in chute)),
        "peak_patch_W_per_m2": run.get("peak_impact_power_W_per_m2", 0.0),
        "peak_patch_centre_m": run.get("peak_impact_power_centre_m"),
        "wear_hot_spot_mm_per_year": run.get("wear_hot_spot_mm_per_year", 0.0),
        "wear_hot_spot_centre_m": run.get("wear_hot_spot_centre_m"),
        "sound_dB": run["sound_levels_dB"],
        "outlet_t_per_h": run["outlet_t_per_h"],
        "anomalies": run["anomalies"],
    }
