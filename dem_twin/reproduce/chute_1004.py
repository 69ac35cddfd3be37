"""The 1004 head chute with and without a curved insert (seed 4.9.2, Graph 4, lines
2867-2885): kinetic energy along the flow.

The seed followed particles ("data threads") from the end of the 1004 belt through the head
chute and plotted their kinetic energy against time: as built, a rise as the stream falls to
the back wall, then a sharp drop at the impact; with a curved insert, a small drop as the
conveyor is left (friction on the insert) and the energy kept after it, "velocity retention"
that "reduces impact and allows a smoother transition".

``run CASE``: ``as_built`` (config/scenes/chute_1004.yaml) or ``insert``
(chute_1004_insert.yaml, the same chute with a curved insert shaped around the as-built
stream), one feed seed; ``as_built_parcels_20`` and ``insert_parcels_20`` run each design
with 20 mm parcels (2.5 times the 8 mm fines against the scene's 3.75, 3.4 times as many, the
surface tension scaled to keep the Bond number; ``study.scaled_parcels``), to show what the
parcels' size does to the figures and to the designs' comparison (issue 24: what parcels
cost). After ``--steady-after`` s it samples every
particle each part (``EVERY`` s) and, for each particle that crosses the pulley's vertical
plane (x = 0, where the belt ends), its time since the crossing (interpolated between the two
parts either side) and its kinetic energy per kilogram (translational and rotational: parcels
differ in mass). Figures (``transit``): the mass-weighted mean specific kinetic energy against
time since leaving the belt in ``BIN`` s bins (the Graph 4 curve); its value in the first bin
(leaving the belt), its peak, its largest fall within one bin and where, the time at which
half the tracked mass has reached the 1005 belt (below ``ARRIVAL_Z``), and the energy there.
With them, the impact energy by wall and on the chute's walls in all, the peak patch's impact
power, the wear hot spot and the microphone's level, over the steady span.

``report RUNS...``: the cases over their seeds and the curve, as markdown.
Geometry: meshes/chute_1004/chute_1004.md and chute_1004_insert.md.
"""

import json
import math
from pathlib import Path

import numpy as np

from ..calibration.trials import Spread
from .study import (
    Prepared,
    run_figures,
    run_record,
    scaled_parcels,
    seeded_scene,
    study_main,
)
from .tables import anomaly_line, by_design, cell, design_table, page_head

DESIGNS = {
    "as_built": "config/scenes/chute_1004.yaml",
    "insert": "config/scenes/chute_1004_insert.yaml",
}
CASES = {design: (design, 1.0) for design in DESIGNS} | {
    f"{design}_parcels_20": (design, 2 / 3) for design in DESIGNS
}
"""Case: (design, parcel size against the scene's 30 mm)."""
EVERY = 0.05
"""Simulated seconds per part: the sampling period of the tracks."""
BIN = 0.05
TRANSIT = 2.0
"""The curve's bins [s] and its span after the belt."""
ARRIVAL_Z = -2.9
"""Below this [m] a particle has reached the 1005 belt (its centre roll at -3.2 m; the spoon's
lip at -2.95 m)."""


class Tracks:
    """Every particle's id, position and specific kinetic energy at each part after
    ``after`` s."""

    def __init__(self, after: float):
        self.after = after
        self.parts: list[tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []

    def __call__(self, twin) -> None:
        if twin.time <= self.after:
            return
        p = twin.particles()
        v2 = np.sum(p["velocity"] ** 2, axis=1)
        w2 = np.sum(p["angular_velocity"] ** 2, axis=1)
        specific = 0.5 * v2 + 0.2 * p["radius"] ** 2 * w2  # solid sphere: I = 0.4 m r^2
        self.parts.append((twin.time, p["id"], p["position"], specific, p["mass"]))


def transit(parts, bin_s: float = BIN, span: float = TRANSIT, arrival_z: float = ARRIVAL_Z):
    """The Graph 4 curve and its figures from ``Tracks.parts`` (module docstring).

    Returns ``edges`` [s], ``mean_J_per_kg`` per bin (NaN where empty), ``mass_kg`` per bin
    (sample mass: a particle counts once per part it is seen in), ``tracked`` (particles that
    crossed) and ``arrival_s`` (per tracked particle that reached ``arrival_z``, its first
    time below it since the crossing)."""
    ids = np.concatenate([p[1] for p in parts])
    t = np.concatenate([np.full(len(p[1]), p[0]) for p in parts])
    x = np.concatenate([p[2][:, 0] for p in parts])
    z = np.concatenate([p[2][:, 2] for p in parts])
    e = np.concatenate([p[3] for p in parts])
    m = np.concatenate([p[4] for p in parts])
    order = np.lexsort((t, ids))
    ids, t, x, z, e, m = (a[order] for a in (ids, t, x, z, e, m))
    same = ids[1:] == ids[:-1]
    # A crossing: consecutive samples of one particle, the first at x <= 0, the next beyond.
    cross = np.nonzero(same & (x[:-1] <= 0.0) & (x[1:] > 0.0))[0]
    # Keep each particle's first crossing only.
    first = np.unique(ids[cross], return_index=True)[1]
    cross = cross[first]
    t_cross = t[cross] + (0.0 - x[cross]) / (x[cross + 1] - x[cross]) * (t[cross + 1] - t[cross])
    # Each sample's time since its particle's crossing (NaN: not after one).
    ends = np.searchsorted(ids, ids[cross], side="right")
    since = np.full(len(ids), np.nan)
    for c, b, tc in zip(cross, ends, t_cross, strict=True):
        since[c + 1 : b] = t[c + 1 : b] - tc
    edges = np.arange(0.0, span + 0.5 * bin_s, bin_s)
    which = np.digitize(np.nan_to_num(since, nan=-1.0), edges) - 1
    ok = (which >= 0) & (which < len(edges) - 1)
    mass = np.bincount(which[ok], m[ok], minlength=len(edges) - 1)
    energy = np.bincount(which[ok], m[ok] * e[ok], minlength=len(edges) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = energy / mass
    arrival = []
    for c, b in zip(cross, ends, strict=True):
        below = np.nonzero(z[c + 1 : b] < arrival_z)[0]
        if len(below):
            arrival.append(since[c + 1 + below[0]])
    return {
        "edges": edges,
        "mean_J_per_kg": mean,
        "mass_kg": mass,
        "tracked": int(len(cross)),
        "arrival_s": np.array(arrival),
    }


def curve_figures(curve: dict) -> dict:
    """The curve's figures: at the belt's end (first bin), peak, largest fall in one bin,
    median arrival on 1005 and the energy in the bin of that arrival."""
    mean, edges = curve["mean_J_per_kg"], curve["edges"]
    centres = 0.5 * (edges[1:] + edges[:-1])
    filled = np.nonzero(~np.isnan(mean))[0]
    if not len(filled):  # nothing left the belt in the tracked span
        keys = ("leaving_J_per_kg", "peak_J_per_kg", "peak_s", "largest_fall_J_per_kg",
                "largest_fall_s", "arrival_s", "arrival_J_per_kg")  # fmt: skip
        return {**dict.fromkeys(keys, math.nan), "tracked": curve["tracked"]}
    fall = -np.diff(mean[filled])
    k = int(np.argmax(fall)) if len(fall) else 0
    arrival = float(np.median(curve["arrival_s"])) if len(curve["arrival_s"]) else math.nan
    at = int(np.clip(np.searchsorted(edges, arrival) - 1, 0, len(mean) - 1))
    return {
        "leaving_J_per_kg": float(mean[filled[0]]),
        "peak_J_per_kg": float(np.nanmax(mean)),
        "peak_s": float(centres[int(np.nanargmax(mean))]),
        "largest_fall_J_per_kg": float(fall[k]) if len(fall) else 0.0,
        "largest_fall_s": float(centres[filled[k + 1]]) if len(fall) else math.nan,
        "arrival_s": arrival,
        "arrival_J_per_kg": float(mean[at]) if not math.isnan(arrival) else math.nan,
        "tracked": curve["tracked"],
    }


def prepare(case: str, seed: int, duration: float, steady_after: float, device: str, out: Path):
    """One case with one feed seed (module docstring), ready to run alone or as a world."""
    design, size = CASES[case]
    path = Path(DESIGNS[design])
    scene = scaled_parcels(seeded_scene(path, seed), size)
    tracks = Tracks(steady_after)

    def finish(summary: dict, start: float) -> dict:
        curve = transit(tracks.parts)
        result = {
            "design": case,
            "parcel_scale": size,
            **run_record(seed, device, duration, steady_after, start),
            "inserted_kg": summary["inserted_kg"],
            **run_figures(summary["run"], scene),
            "transit": curve_figures(curve),
            "curve": {
                "edges_s": curve["edges"].round(4).tolist(),
                "mean_J_per_kg": [None if math.isnan(v) else round(float(v), 4)
                                  for v in curve["mean_J_per_kg"]],
                "mass_kg": curve["mass_kg"].round(3).tolist(),
            },
        }  # fmt: skip
        (out / "figures.json").write_text(json.dumps(result, indent=2))
        return result

    return Prepared(scene, path, out, duration, steady_after, EVERY, tracks, finish)


def _wall(name: str):
    return lambda r: r["wall_impact_energy_J"].get(name, math.nan)


ROWS = (
    ("KE leaving the belt (first bin) [J/kg]", lambda r: r["transit"]["leaving_J_per_kg"]),
    ("KE peak [J/kg]", lambda r: r["transit"]["peak_J_per_kg"]),
    ("KE peak at [s after the belt]", lambda r: r["transit"]["peak_s"]),
    ("largest fall in one bin [J/kg]", lambda r: r["transit"]["largest_fall_J_per_kg"]),
    ("largest fall at [s]", lambda r: r["transit"]["largest_fall_s"]),
    ("arrival on 1005, median [s]", lambda r: r["transit"]["arrival_s"]),
    ("KE at arrival [J/kg]", lambda r: r["transit"]["arrival_J_per_kg"]),
    ("chute walls, impact energy [J]", lambda r: r["chute_impact_energy_J"]),
    ("back wall [J]", _wall("back_wall")),
    ("insert [J]", _wall("insert")),
    ("spoon [J]", _wall("spoon")),
    ("side plates [J]", _wall("side_plates")),
    ("belt 1005 [J]", _wall("belt_1005")),
    ("peak patch impact power [W/m^2]", lambda r: r["peak_patch_W_per_m2"]),
    ("wear hot spot [mm/year]", lambda r: r["wear_hot_spot_mm_per_year"]),
    ("mic_1004 [dB]", lambda r: r["sound_dB"]["mic_1004"]),
    ("1005 outlet [t/h]", lambda r: r["outlet_t_per_h"]["belt_1005_out"]),
)


def write_report(runs: list[dict]) -> str:
    """Both designs' figures over their seeds, then the curve bin by bin."""
    by = by_design(runs, "as_built")
    title = "1004 head chute: kinetic energy along the flow, as built and with a curved insert"
    lines = page_head(title, runs, by, "as_built")
    lines += design_table(by, ROWS, "as_built")
    lines += [
        "",
        "Specific kinetic energy [J/kg] against time since leaving the belt (the seed's Graph"
        " 4), mass-weighted over the tracked particles:",
        "",
        "| time [s] | " + " | ".join(by) + " |",
        "|---" * (1 + len(by)) + "|",
    ]
    edges = runs[0]["curve"]["edges_s"]
    for k in range(len(edges) - 1):
        cells = []
        for rs in by.values():
            values = [r["curve"]["mean_J_per_kg"][k] for r in rs]
            cells.append(cell(Spread([math.nan if v is None else v for v in values])))
        lines.append(f"| {edges[k]:.2f}-{edges[k + 1]:.2f} | " + " | ".join(cells) + " |")
    lines += ["", anomaly_line(runs)]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    options = {
        "--duration": (6.0, "simulated s"),
        "--steady-after": (2.5, "figures and tracks cover the time after this [s]"),
    }
    keys = ("design", "transit")
    return study_main(
        argv, __spec__.name, __doc__, CASES, options, None, keys, write_report, prepare=prepare
    )


if __name__ == "__main__":
    raise SystemExit(main())
