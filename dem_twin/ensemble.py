"""Ensembles of a sweep (``dem-twin sweep`` with an ``ensemble`` section): each combination of
the variants runs as several members, each with its own feed seeds and its inputs and bulk
material drawn around the combination's values, and the members' spread is reported.

A plant engineer's question "how much does the wear map move when the moisture is known only
to 1 wt %?" is such an ensemble::

    ensemble:
      members: 8                 # runs per combination of the variants
      seed: 1                    # the draws' seed: the same spec draws the same members
      perturb:                   # normal draws around the combination's value (standard
        moisture: 1.0            #   deviations: wt %, m/s, t/h), clipped to >= 0
        belt_speed: 0.1          #   (moisture, feed rate)
        feed_rate: 25.0
        material:                # the bulk material's properties: relative standard
          friction: 0.05         #   deviations (0.05: 5 %); restitution kept in (0, 1]
          restitution: 0.1

Every member draws new feed seeds (chaotic flows differ between seeds even with nothing
perturbed: ``perturb`` may be empty, and the ensemble then measures the seed-to-seed spread).
The statistics (``statistics``): for each combination, every figure of the table over its
finished members (mean, standard deviation, standard error) in ``ensemble.csv``, and the
patch map's impact energy and wear rate per patch and the impact grid's energy per cell (mean
and standard deviation over the members) in ``ensemble/<combination>.npz``.
"""

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

INPUTS = ("moisture", "belt_speed", "feed_rate")
"""Perturbed inputs: absolute standard deviations (wt %, m/s, t/h)."""
MATERIAL_KEYS = ("friction", "rolling_friction", "restitution", "density", "youngs_modulus")
"""Perturbed bulk-material properties: relative standard deviations."""
MAPS = ("impact_energy_per_m2", "wear_rate")
"""The patch map's fields whose member mean and spread are kept."""


class EnsembleError(ValueError):
    """An ``ensemble`` section that cannot run: the file, the key and what was expected."""


@dataclass
class Ensemble:
    members: int
    seed: int
    perturb: dict = field(default_factory=dict)
    """Input: standard deviation (``INPUTS``)."""
    material: dict = field(default_factory=dict)
    """Bulk-material property: relative standard deviation (``MATERIAL_KEYS``)."""

    def draw(self, combination: int, member: int, base: dict) -> dict:
        """Member ``member`` of combination ``combination``: its inputs (key: value, from the
        combination's ``base`` values), its bulk material's properties (``material.KEY``)
        and its feed seed (``feed_seed``). The draws depend only on the spec's seed and the
        two indices, so a re-run of the spec (or one member alone) draws the same."""
        rng = np.random.default_rng([self.seed, combination, member])
        out = {"feed_seed": int(rng.integers(1, 2**31 - 1))}
        for key, sd in self.perturb.items():
            value = base[key] + sd * rng.standard_normal()
            out[key] = max(value, 0.0) if key != "belt_speed" else value
        for key, rel in self.material.items():
            value = base[f"material.{key}"] * (1.0 + rel * rng.standard_normal())
            if key == "restitution":
                value = min(value, 1.0)
            floor = (
                0.0 if key in ("friction", "rolling_friction") else 1e-3 * base[f"material.{key}"]
            )
            out[f"material.{key}"] = max(value, floor)
        return out


def parse_ensemble(data, source: Path) -> Ensemble | None:
    """The spec's ``ensemble`` section (None where it has none)."""
    if data is None:
        return None
    if not isinstance(data, dict):
        raise EnsembleError(f"{source}: ensemble: expected a mapping")
    unknown = set(data) - {"members", "seed", "perturb"}
    if unknown:
        raise EnsembleError(f"{source}: ensemble: unknown keys {sorted(unknown)}")
    members = data.get("members")
    if isinstance(members, bool) or not isinstance(members, int) or members < 2:
        raise EnsembleError(f"{source}: ensemble.members: expected an integer >= 2")
    seed = data.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise EnsembleError(f"{source}: ensemble.seed: expected an integer >= 0")
    perturb = data.get("perturb") or {}
    if not isinstance(perturb, dict) or set(perturb) - {*INPUTS, "material"}:
        raise EnsembleError(
            f"{source}: ensemble.perturb: expected a mapping with keys among "
            f"{[*INPUTS, 'material']}"
        )
    inputs = {
        k: _deviation(v, f"ensemble.perturb.{k}", source)
        for k, v in perturb.items()
        if k != "material"
    }
    raw = perturb.get("material") or {}
    if not isinstance(raw, dict) or set(raw) - set(MATERIAL_KEYS):
        raise EnsembleError(
            f"{source}: ensemble.perturb.material: expected a mapping with keys among "
            f"{list(MATERIAL_KEYS)}"
        )
    material = {k: _deviation(v, f"ensemble.perturb.material.{k}", source) for k, v in raw.items()}
    return Ensemble(members, seed, inputs, material)


def _deviation(value, key: str, source: Path) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise EnsembleError(f"{source}: {key}: expected a finite standard deviation")
    if value < 0:
        raise EnsembleError(f"{source}: {key}: expected >= 0, got {value!r}")
    return float(value)


def group_of(record: dict) -> str:
    """The combination a member's record belongs to (its case name without the member)."""
    return record["case"].rsplit("_member-", 1)[0]


def statistics(records: list[dict], cases_folder: Path, out: Path) -> list[dict]:
    """Each combination's figures over its finished members (``ensemble.csv`` in ``out``) and
    its maps' mean and spread (``out/ensemble/<combination>.npz``); returns the rows."""
    groups: dict[str, list[dict]] = {}
    for r in records:
        if r["status"] == "ok" and "member" in r["labels"]:
            groups.setdefault(group_of(r), []).append(r)
    rows = []
    for group, members in groups.items():
        keys = dict.fromkeys(k for r in members for k in r.get("figures", {}))
        for key in keys:
            values = [r["figures"].get(key) for r in members]
            values = np.array([v for v in values if v is not None], dtype=float)
            if len(values) == 0:
                continue
            sd = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
            rows.append(
                {
                    "combination": group,
                    "figure": key,
                    "members": len(values),
                    "mean": float(np.mean(values)),
                    "std": sd,
                    "standard_error": sd / math.sqrt(len(values)),
                }
            )
        _maps(group, [cases_folder / r["case"] for r in members], out)
    if rows:
        with open(out / "ensemble.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    return rows


def _maps(group: str, folders: list[Path], out: Path) -> None:
    """The members' maps, element by element: the patch map's ``MAPS`` (a scene with mesh
    walls) and the impact grid's energy per cell (``grid_*``), mean and standard deviation
    over the members on the same geometry (a combination is one design)."""
    fields = {}
    for file, names, kept, prefix in (
        ("patches.npz", MAPS, ("centre", "wall"), ""),
        ("grids.npz", ("impact_energy",), ("lower", "cell_size"), "grid_"),
    ):
        loaded = [np.load(f / file) for f in folders if (f / file).is_file()]
        if len(loaded) < 2:
            continue
        shape = loaded[0][names[0]].shape
        same = [d for d in loaded if d[names[0]].shape == shape]
        fields.update({prefix + k: loaded[0][k] for k in kept})
        fields[prefix + "members"] = len(same)
        for name in names:
            stack = np.stack([d[name] for d in same]).astype(float)
            fields[f"{prefix}{name}_mean"] = stack.mean(axis=0)
            fields[f"{prefix}{name}_std"] = stack.std(axis=0, ddof=1)
    if fields:
        (out / "ensemble").mkdir(parents=True, exist_ok=True)
        np.savez_compressed(out / "ensemble" / f"{group}.npz", **fields)


def report_lines(rows: list[dict]) -> list[str]:
    """``sweep.md``'s ensemble section: each combination's figures, mean +- s.e. (s spread)."""
    if not rows:
        return []
    lines = ["## Ensemble: each combination over its members", ""]
    lines += ["| combination | figure | members | mean | spread (s) | standard error |"]
    lines += ["|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['combination']} | {r['figure']} | {r['members']} | {r['mean']:.4g} | "
            f"{r['std']:.3g} | {r['standard_error']:.3g} |"
        )
    lines += ["", "Maps' mean and spread per patch and grid cell: `ensemble/<combination>.npz`."]
    return lines + [""]


# ----------------------------------------------------------------------- live worlds' windows
GRID_CHANNELS = ("impact_energy", "impact_count", "outside_count")
"""The impact grid's window channels the worlds' statistics cover."""
SOUND_KEYS = ("sound_levels", "sound_levels_a", "sound_bands")
"""The microphone levels [dB] the worlds' statistics cover (overall, A-weighted, bands)."""


def window_statistics(frames: list[dict]) -> dict[str, dict]:
    """The mean and the spread (sample standard deviation; 0 for one world) over the worlds'
    frames of one window (``Twin.frame()``), each as a frame of the same layout holding the
    impact grid's window channels (where every world has a grid of one shape) and the levels
    of the microphones every world has (by name): {"mean": frame, "spread": frame}."""
    out = {"mean": {}, "spread": {}}

    def both(values: list) -> tuple:
        stack = np.asarray(values, dtype=np.float64)
        spread = stack.std(axis=0, ddof=1) if len(stack) > 1 else np.zeros_like(stack[0])
        return stack.mean(axis=0), spread

    grids = [f.get("sensors") for f in frames]
    shapes = {tuple(g["grid_shape"]) if g else None for g in grids}
    if len(shapes) == 1 and None not in shapes:
        first = grids[0]
        for key in out:
            out[key]["sensors"] = {"start": first["start"], "end": first["end"], "window": {}}
        for channel in GRID_CHANNELS:
            mean, spread = both([g["window"][channel] for g in grids])
            if channel != "impact_energy":  # counts: to the nearest whole count
                mean, spread = np.rint(mean), np.rint(spread)
            out["mean"]["sensors"]["window"][channel] = mean
            out["spread"]["sensors"]["window"][channel] = spread
    names = [set(f.get("sound_levels", {})) for f in frames]
    common = [n for n in frames[0].get("sound_levels", {}) if all(n in s for s in names)]
    if common:
        for key in SOUND_KEYS:
            out["mean"][key], out["spread"][key] = {}, {}
            for name in common:
                mean, spread = both([f[key][name] for f in frames])
                out["mean"][key][name], out["spread"][key][name] = mean, spread
    return out


def apply_draw(scene: dict, drawn: dict, bulk: list[str]) -> None:
    """A member's draw (``Ensemble.draw``) into its scene dict: the bulk materials'
    (``bulk``) drawn properties, and its feeders' seeds."""
    for key, value in drawn.items():
        if key.startswith("material."):
            for name in bulk:
                entry = scene["materials"].get(name) or {}
                scene["materials"][name] = {**entry, key.removeprefix("material."): value}
    for k, f in enumerate(f for f in scene.get("feeders") or [] if isinstance(f, dict)):
        f["seed"] = drawn["feed_seed"] + k


def live_members(ensemble: Ensemble, scene: dict) -> list[tuple[dict, dict]]:
    """The ensemble's members around a live scene (a self-contained scene dict, as
    ``scene.files.scene_dict`` makes): each member's scene (its bulk material's properties
    drawn, its feeders on seeds of their own) and its inputs' offsets (``perturb``'s inputs,
    drawn around the scene's own values), which the live loop adds to each plant input."""
    import copy

    from .scene import load_scene
    from .scene.scene import TONNES_PER_HOUR

    loaded = load_scene(copy.deepcopy(scene))
    if not loaded.feeders:
        raise EnsembleError("ensemble: the scene has no feeder, so no bulk material")
    names = [m.name for m in loaded.materials]
    bulk = list(dict.fromkeys(names[f.material] for f in loaded.feeders))
    material = loaded.materials[names.index(bulk[0])]
    base = {f"material.{k}": getattr(material, k) for k in ensemble.material}
    base["moisture"] = material.moisture
    base["feed_rate"] = sum(f.mass_flow for f in loaded.feeders) / TONNES_PER_HOUR
    belt = loaded.fed_belt()
    base["belt_speed"] = loaded.wall(belt).belt_speed if belt else 0.0
    members = []
    for member in range(ensemble.members):
        drawn = ensemble.draw(0, member, base)
        out = copy.deepcopy(scene)
        apply_draw(out, drawn, bulk)
        out["name"] = f"{out.get('name', 'scene')}_member-{member:02d}"
        offsets = {key: drawn[key] - base[key] for key in ensemble.perturb}
        members.append((out, offsets))
    return members


def read_ensemble(path) -> Ensemble:
    """An ensemble file: a mapping with the keys of a sweep's ``ensemble`` section."""
    import yaml

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise EnsembleError(f"{path}: cannot read the ensemble ({exc})") from None
    return parse_ensemble(data, path)


def live_worlds(scene, others=(), ensemble_file=None, device: str = "cpu"):
    """The twin the live loop drives: ``scene`` alone, or world 0 of a batch with ``others``
    (scene files) or with ``ensemble_file``'s members drawn around ``scene``; returns the twin
    and each other world's input offsets (``LiveTwin.offsets``; none for scene files)."""
    from .scene.files import scene_dict
    from .twin import Twin
    from .worlds import Worlds

    others = list(others)
    if others and ensemble_file:
        raise EnsembleError("worlds and ensemble: give one of them")
    offsets = []
    if ensemble_file:
        members = live_members(read_ensemble(ensemble_file), scene_dict(Path(scene)))
        others, offsets = [m for m, _ in members], [o for _, o in members]
    if not others:
        return Twin(scene, device=device), offsets
    return Worlds([scene, *others], device=device)[0], offsets
