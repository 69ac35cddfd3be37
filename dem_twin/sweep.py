"""``dem-twin sweep SPEC.yaml``: a design study, every combination of its variants run
offline as a Ray task.

A spec names a base scene, the variants and the simulated duration::

    name: chute_633_designs
    scene: ../scenes/chute_633.yaml      # the base scene (paths are relative to the spec)
    duration: 6.0                        # simulated seconds per case
    steady_after: 3.0                    # figures cover only the time after this [s]
    report_every: 0.5                    # one frame (and recording window) per this [s]
    device: auto                         # auto: a GPU per task where Ray has GPUs, else CPU
    record: true                         # each case records its MCAP (replayable)
    worlds: 8                            # cases per task, stepped as worlds of one solver
    belt: belt_633                       # the belt belt_speed sets (default: the feed belt)
    variants:                            # every combination runs, in this order
      design:                            # alternative scenes (meshes): label: scene file
        baseline: ../scenes/chute_633.yaml
        option1: ../scenes/chute_633_option1.yaml
      material:                          # the bulk material: label: material definition
        lime: {library: lime}
      moisture: [0.0, 4.0]               # wt % of the bulk material
      belt_speed: [2.2, 2.6, 3.0]        # m/s
      feed_rate: [400.0, 500.0]          # t/h of every feeder (or of ``feeder:``)

Each case writes ``cases/<case>/``: ``scene.yaml`` (the scene it ran, self-contained: rerun
it with ``dem-twin run``), the run's files (``dem-twin run --out``: grids, wear, flows, maps,
summary.json), ``recording.mcap`` and ``case.json`` (its labels, figures and status), last, so
that a case with a ``case.json`` whose status is ``ok`` is finished and a re-run skips it
(unless the spec now gives it another scene or duration: the record holds a fingerprint). A
case that fails (bad input, a crash) is reported with its error and the others go on; a
re-run tries it again. The sweep then writes ``table.csv`` (one row per case: peak and total
impact energy, each wall's impact energy, wear hot spot, sound levels, mass flow, wall time)
and ``sweep.md`` with comparison plots.

With ``worlds`` above 1, each task runs that many cases together as the worlds of one solver
(``worlds.Worlds``: the launches a small chute leaves idle on a GPU step them all), each into
its own folder as alone; on the CPU each case's figures are then those of its run alone, bit
for bit. Cases whose scenes differ in a solver option run one by one.

It runs on a local Ray instance (``--workers`` CPUs and ``--gpus`` GPUs, default all) unless
``--address`` joins an existing cluster, whose nodes must have dem_twin installed and see the
spec's files at the same paths (a shared file system) and write to the output folder.
"""

import argparse
import copy
import hashlib
import itertools
import json
import math
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import yaml

from .ensemble import EnsembleError, apply_draw, parse_ensemble
from .helptext import first_paragraph

AXES = ("design", "material", "moisture", "belt_speed", "feed_rate")
"""Variant axes, in the order a case's name lists them."""
NAMED_AXES = ("design", "material")
"""Axes whose values are labelled (label: scene file or material definition)."""


class SweepError(ValueError):
    """A spec that cannot run: the file, the key and what was expected."""


@dataclass
class Case:
    name: str
    labels: dict  # axis -> label (named axes) or value (numeric axes)
    scene: dict  # the scene to run, self-contained (absolute mesh paths)
    key: str = ""  # fingerprint of what the case runs: scene and run settings


@dataclass
class Spec:
    name: str
    duration: float
    steady_after: float
    report_every: float
    device: str
    record: bool
    cases: list[Case]
    worlds: int = 1
    """Cases per task, stepped together as worlds of one solver."""


def _number(value, key: str, source: Path, low: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SweepError(f"{source}: {key}: expected a finite number, got {value!r}")
    if value < low:
        raise SweepError(f"{source}: {key}: expected >= {low}, got {value!r}")
    return float(value)


def _label(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def load_spec(path) -> Spec:
    """Read and check a sweep spec; its cases are the product of the variants."""
    from .scene.scene import scene_dict

    source = Path(path)
    try:
        data = yaml.safe_load(source.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise SweepError(f"{source}: cannot read the spec ({exc})") from None
    if not isinstance(data, dict):
        raise SweepError(f"{source}: expected a mapping of keys")
    known = {"name", "scene", "duration", "steady_after", "report_every", "device", "record"}
    known |= {"worlds"}
    unknown = set(data) - known - {"variants", "belt", "feeder", "ensemble"}
    if unknown:
        raise SweepError(f"{source}: unknown keys {sorted(unknown)}")
    duration = _number(data.get("duration"), "duration", source)
    if duration <= 0:
        raise SweepError(f"{source}: duration: expected > 0 simulated seconds")
    steady_after = _number(data.get("steady_after", 0.0), "steady_after", source)
    report_every = _number(data.get("report_every", 0.5), "report_every", source)
    if not 0 < report_every <= duration:
        raise SweepError(f"{source}: report_every: expected > 0 and <= duration {duration}")
    if steady_after >= duration:
        raise SweepError(f"{source}: steady_after: expected < duration {duration}")
    worlds = data.get("worlds", 1)
    if isinstance(worlds, bool) or not isinstance(worlds, int) or worlds < 1:
        raise SweepError(f"{source}: worlds: expected a whole number of cases per task >= 1")
    device = data.get("device", "auto")
    if device not in ("auto", "cpu", "cuda"):
        raise SweepError(f"{source}: device: expected auto, cpu or cuda, got {device!r}")
    variants = data.get("variants") or {}
    if not isinstance(variants, dict) or set(variants) - set(AXES):
        raise SweepError(f"{source}: variants: expected a mapping with keys among {AXES}")

    def scene_file(value, key):
        file = (source.parent / str(value)).resolve()
        if not file.is_file():
            raise SweepError(f"{source}: {key}: no scene file {file}")
        return file

    axes: dict[str, list] = {}
    for axis in AXES:
        if axis not in variants:
            continue
        values = variants[axis]
        if axis in NAMED_AXES:
            if not isinstance(values, dict) or not values:
                raise SweepError(f"{source}: variants.{axis}: expected label: value pairs")
            if axis == "design":
                values = {str(k): scene_file(v, f"variants.design.{k}") for k, v in values.items()}
            elif not all(isinstance(v, dict) for v in values.values()):
                raise SweepError(f"{source}: variants.material: expected material mappings")
            axes[axis] = [(str(k), v) for k, v in values.items()]
        else:
            if not isinstance(values, list) or not values:
                raise SweepError(f"{source}: variants.{axis}: expected a list of numbers")
            low = -math.inf if axis == "belt_speed" else 0.0
            axes[axis] = [(v, _number(v, f"variants.{axis}", source, low)) for v in values]
    if "design" not in axes:
        if "scene" not in data:
            raise SweepError(f"{source}: expected scene (or variants.design)")
        axes = {"design": [("base", scene_file(data["scene"], "scene"))], **axes}
    try:
        ensemble = parse_ensemble(data.get("ensemble"), source)
    except EnsembleError as exc:
        raise SweepError(str(exc)) from None
    cases = []
    for index, combo in enumerate(itertools.product(*axes.values())):
        labels, scene = {}, None
        for axis, (label, value) in zip(axes, combo, strict=True):
            labels[axis] = label
            if axis == "design":
                scene = scene_dict(value)
            else:
                _apply(scene, axis, value, data, source)
        name = "_".join(f"{axis}-{_label(labels[axis])}" for axis in axes).replace("/", "-")
        if ensemble is None:
            cases.append(Case(name, labels, scene))
        else:
            cases += _members(ensemble, index, Case(name, labels, scene), data, source)
    spec = Spec(
        name=str(data.get("name", source.stem)),
        duration=duration,
        steady_after=steady_after,
        report_every=report_every,
        device=device,
        record=bool(data.get("record", True)),
        cases=cases,
        worlds=worlds,
    )
    for case in cases:
        settings = [case.scene, duration, steady_after, report_every, spec.record]
        text = json.dumps(settings, sort_keys=True, default=str)
        case.key = hashlib.sha256(text.encode()).hexdigest()[:16]
    return spec


def _members(ensemble, index: int, case: Case, spec: dict, source: Path) -> list[Case]:
    """The ensemble's members of one combination of the variants (dem_twin/ensemble.py)."""
    from .scene import SceneError, load_scene

    feeders = [f for f in case.scene.get("feeders") or [] if isinstance(f, dict)]
    bulk = list(dict.fromkeys(f.get("material") for f in feeders))
    if not bulk:
        raise SweepError(f"{source}: ensemble: the scene has no feeder, so no bulk material")
    try:
        loaded = load_scene(copy.deepcopy(case.scene))
    except SceneError as exc:
        raise SweepError(f"{source}: ensemble: {case.name}: {exc}") from None
    material = next(m for m in loaded.materials if m.name == bulk[0])
    base = {f"material.{k}": getattr(material, k) for k in ensemble.material}
    base["moisture"] = material.moisture
    rates = [f.get("mass_flow") for f in _rated_feeders(case.scene, spec)]
    base["feed_rate"] = rates[0] if rates else None
    speeds = [b.get("speed") for b in _speed_belts(case.scene, spec)[0]]
    base["belt_speed"] = speeds[0] if speeds else None
    for key in ensemble.perturb:
        if base[key] is None:
            raise SweepError(f"{source}: ensemble.perturb.{key}: the scene sets no {key}")
    out = []
    for member in range(ensemble.members):
        drawn = ensemble.draw(index, member, base)
        scene = copy.deepcopy(case.scene)
        for axis in ("moisture", "belt_speed", "feed_rate"):
            if axis in drawn:
                _apply(scene, axis, drawn[axis], spec, source)
        liquid = scene.setdefault("liquid", {})
        if "moisture" in drawn and drawn["moisture"] > liquid.get("max_moisture", 0.0):
            liquid["max_moisture"] = drawn["moisture"]  # the bridges' reach sized to fit
        apply_draw(scene, drawn, bulk)
        labels = {**case.labels, "member": member}
        labels.update({f"{k}_drawn": v for k, v in drawn.items() if k != "feed_seed"})
        labels["feed_seed"] = drawn["feed_seed"]
        out.append(Case(f"{case.name}_member-{member:02d}", labels, scene))
    try:  # a perturbation the scene refuses (a calibrated entry's stiffness) fails here
        load_scene(copy.deepcopy(out[0].scene))
    except SceneError as exc:
        raise SweepError(f"{source}: ensemble.perturb: {out[0].name}: {exc}") from None
    return out


def _apply(scene: dict, axis: str, value, spec: dict, source: Path) -> None:
    """Set one variant's value in a scene dict (its ``extends`` chain already merged)."""
    feeders = [f for f in scene.get("feeders") or [] if isinstance(f, dict)]
    bulk = {f.get("material") for f in feeders}
    if axis in ("material", "moisture") and not bulk:
        raise SweepError(f"{source}: {axis}: the scene has no feeder, so no bulk material")
    if axis == "feed_rate" and not _rated_feeders(scene, spec):
        raise SweepError(f"{source}: feed_rate: the scene has no feeder {spec.get('feeder')!r}")
    if axis == "material":
        materials = scene.setdefault("materials", {})
        for name in bulk:
            materials[name] = copy.deepcopy(value)
    elif axis == "moisture":
        for name in bulk:
            scene["materials"][name] = {**(scene["materials"].get(name) or {}), "moisture": value}
    elif axis == "feed_rate":
        for f in _rated_feeders(scene, spec):
            f["mass_flow"] = value
    elif axis == "belt_speed":
        hits, wanted = _speed_belts(scene, spec)
        if not hits:
            raise SweepError(f"{source}: belt_speed: the scene has no belt {wanted!r}")
        for b in hits:
            b["speed"] = value


def _rated_feeders(scene: dict, spec: dict) -> list[dict]:
    """The feeders ``feed_rate`` sets: the spec's ``feeder``, or every one."""
    wanted = spec.get("feeder")
    feeders = [f for f in scene.get("feeders") or [] if isinstance(f, dict)]
    return [f for f in feeders if wanted in (None, f.get("name"))]


def _speed_belts(scene: dict, spec: dict) -> tuple[list[dict], str | None]:
    """The belts ``belt_speed`` sets (the spec's ``belt``, else the feed belt, else every
    one) and the name asked for."""
    feeders = [f for f in scene.get("feeders") or [] if isinstance(f, dict)]
    wanted = spec.get("belt") or next((f["on_belt"] for f in feeders if f.get("on_belt")), None)
    return [b for b in scene.get("belts") or [] if wanted in (None, b.get("name"))], wanted


# --------------------------------------------------------------------------------- a case
def run_case(case: Case, folder: str, spec: Spec, device: str) -> dict:
    """Run one case into ``folder`` (on a Ray worker); returns its record (never raises)."""
    from . import Twin
    from .offline import run_offline

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    record = _failed(case, device)
    start = time.perf_counter()
    try:
        scene_path = out / "scene.yaml"
        scene_path.write_text(yaml.safe_dump(case.scene, sort_keys=False))
        twin = Twin(scene_path, device=device)
        summary = run_offline(
            twin,
            scene_path,
            spec.duration,
            device,
            spec.report_every,
            out,
            spec.steady_after,
            str(out / "recording.mcap") if spec.record else None,
            progress=None,
        )
        record.update(status="ok", figures=figures(summary["run"]), run=_strip(summary))
    except Exception as exc:  # a failing case is reported, and the sweep goes on
        record.update(error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
    record["wall_s"] = time.perf_counter() - start
    (out / "case.json").write_text(json.dumps(record, indent=2))
    return record


def _failed(case: Case, device: str) -> dict:
    """A case's record before it has run (failed until it says otherwise)."""
    return {"case": case.name, "labels": case.labels, "key": case.key, "device": device,
            "status": "failed"}  # fmt: skip


def run_pack(cases: list[Case], folders: list[str], spec: Spec, device: str) -> list[dict]:
    """Run ``cases`` together as the worlds of one solver, each into its folder; returns
    their records (never raises). Scenes that cannot share a solver run one by one."""
    from .offline import run_worlds_offline
    from .worlds import Worlds

    outs = [Path(f) for f in folders]
    paths = []
    for case, out in zip(cases, outs, strict=True):
        out.mkdir(parents=True, exist_ok=True)
        paths.append(out / "scene.yaml")
        paths[-1].write_text(yaml.safe_dump(case.scene, sort_keys=False))
    records = [_failed(c, device) for c in cases]
    start = time.perf_counter()
    try:
        worlds = Worlds(paths, device=device)
    except Exception:  # scenes that cannot share a solver, or one that does not load: each
        # case runs alone (and a failing one reports its own error)
        return [run_case(c, f, spec, device) for c, f in zip(cases, folders, strict=True)]
    try:
        recs = [str(out / "recording.mcap") if spec.record else None for out in outs]
        summaries = run_worlds_offline(
            worlds, paths, spec.duration, device, spec.report_every, outs, spec.steady_after, recs
        )
        for record, summary in zip(records, summaries, strict=True):
            record.update(status="ok", figures=figures(summary["run"]), run=_strip(summary))
            record["worlds"] = len(cases)
    except Exception as exc:  # the pack fails together: each case reports the error
        for record in records:
            record.update(error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
    for record, out in zip(records, outs, strict=True):
        record["wall_s"] = time.perf_counter() - start
        (out / "case.json").write_text(json.dumps(record, indent=2))
    return records


def _strip(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in ("run", "outputs")}


def figures(run: dict) -> dict:
    """The key figures of a run's file-sink summary (the table's columns)."""
    out = {
        "total_impact_energy_J": run.get("total_impact_energy_J"),
        "peak_cell_energy_J": run.get("peak_cell_energy_J"),
        "wear_hot_spot_mm_per_year": run.get("wear_hot_spot_mm_per_year"),
    }
    for name, wall in (run.get("walls") or {}).items():
        out[f"{name}_impact_energy_J"] = wall.get("impact_energy_J")
    for name, level in (run.get("sound_levels_dB") or {}).items():
        out[f"{name}_dB"] = level
    for name, flow in (run.get("outlet_t_per_h") or {}).items():
        out[f"{name}_t_per_h"] = flow
    return out


# --------------------------------------------------------------------------------- the sweep
def finished(case: Case, folder: Path) -> dict | None:
    """A finished case's record (its case.json with status ok, run with the scene and
    settings the spec gives it now), else None. Its figures are read again from the run's
    summary.json, so a table gains the columns a newer dem_twin reports without a re-run."""
    try:
        record = json.loads((folder / "case.json").read_text())
        if record.get("status") != "ok" or record.get("key") != case.key:
            return None
        record["figures"] = figures(json.loads((folder / "summary.json").read_text()))
    except (OSError, ValueError):
        return None
    return record


def sweep(
    spec: Spec,
    out: Path,
    address: str | None = None,
    workers: int | None = None,
    log=print,
    gpus: int | None = None,
) -> list[dict]:
    """Run every unfinished case of ``spec`` on Ray; returns every case's record.

    ``address``: join that cluster; else a local instance with ``workers`` CPUs and ``gpus``
    GPUs (default: all this machine has)."""
    import ray

    out = Path(out).resolve()
    records, todo = {}, []
    for case in spec.cases:
        done = finished(case, out / "cases" / case.name)
        if done is not None:
            records[case.name] = done
        else:
            todo.append(case)
    log(f"sweep {spec.name}: {len(spec.cases)} cases, {len(records)} finished before")
    if todo:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, num_gpus=gpus, include_dashboard=False, log_to_driver=False)
        try:
            gpus = ray.cluster_resources().get("GPU", 0) if spec.device != "cpu" else 0
            if spec.device == "cuda" and not gpus:
                raise SweepError("device cuda: the Ray cluster has no GPU")
            task = ray.remote(num_cpus=1, num_gpus=1 if gpus else 0, max_retries=0)(_task)
            log(f"on Ray: {ray.cluster_resources().get('CPU', 0):g} CPUs, {gpus:g} GPUs")
            packs = [todo[k : k + spec.worlds] for k in range(0, len(todo), spec.worlds)]
            pending = {
                task.remote(pack, [str(out / "cases" / c.name) for c in pack], spec): pack
                for pack in packs
            }
            while pending:
                (ref,), _ = ray.wait(list(pending), num_returns=1)
                pack = pending.pop(ref)
                try:
                    done = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died (a crash, memory)
                    done = []
                    for case in pack:
                        record = {"case": case.name, "labels": case.labels, "status": "failed"}
                        record["error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0]}"
                        done.append(record)
                for record in done:
                    records[record["case"]] = record
                    log(_progress(record, len(records), len(spec.cases)))
        finally:
            ray.shutdown()
    ordered = [records[c.name] for c in spec.cases]
    from .ensemble import report_lines, statistics
    from .sinks.sweep_report import write_report, write_table

    write_table(ordered, out / "table.csv")
    write_report(spec, ordered, out, report_lines(statistics(ordered, out / "cases", out)))
    return ordered


def _task(pack: list[Case], folders: list[str], spec: Spec) -> list[dict]:
    import ray

    device = spec.device
    if device == "auto":
        device = "cuda" if ray.get_gpu_ids() else "cpu"
    if len(pack) == 1:
        return [run_case(pack[0], folders[0], spec, device)]
    return run_pack(pack, folders, spec, device)


def _progress(record: dict, done: int, total: int) -> str:
    head = f"[{done}/{total}] {record['case']}"
    if record["status"] != "ok":
        return f"{head}: FAILED: {record.get('error')}"
    f = record["figures"]
    return (
        f"{head}: {record['wall_s']:.0f} s on {record['device']}, impact energy "
        f"{f['total_impact_energy_J']:.3g} J, peak cell {f['peak_cell_energy_J']:.3g} J"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin sweep", description=first_paragraph(__doc__))
    parser.add_argument("spec", help="sweep spec (YAML)")
    parser.add_argument("--out", default=None, help="output folder (default sweeps/<name>)")
    parser.add_argument("--address", default=None, help="join this Ray cluster (ray://...)")
    parser.add_argument("--workers", type=int, default=None, help="local Ray CPUs")
    parser.add_argument("--gpus", type=int, default=None, help="local Ray GPUs (default: all)")
    args = parser.parse_args(argv)
    try:
        spec = load_spec(args.spec)
        out = Path(args.out) if args.out else Path("sweeps") / spec.name
        start = time.monotonic()
        records = sweep(
            spec, out, args.address, args.workers, lambda s: print(s, flush=True), args.gpus
        )
    except SweepError as exc:
        print(f"dem-twin sweep: {exc}", file=sys.stderr)
        return 2
    failed = [r["case"] for r in records if r["status"] != "ok"]
    print(
        f"sweep {spec.name}: {len(records) - len(failed)}/{len(records)} cases ok in "
        f"{time.monotonic() - start:.0f} s; table {out / 'table.csv'}, report {out / 'sweep.md'}"
    )
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
