"""The 1401 hopper's curved insert (seed 3.4.3-3.4.7): the 2D design against the 3D plant.

The insert was designed in 2D, on the hopper's longitudinal section, where it passed the coal;
in the plant it blocked almost at once, the coal spreading across the hopper onto its 45 deg
side walls and congesting where they meet the insert (seed 1773-1785). ``run DESIGN``: the
plant (``3d``, config/scenes/hopper_1401.yaml: 500 t/h over the hopper) or the 2D design
(``2d``, hopper_1401_2d.yaml: a 0.3 m slice of the same CAD between frictionless walls,
150 t/h, the same feed per metre across the 1.0 m outlet), one feed seed, and records every
0.25 s:

* the coal held up in the hopper (between the outlet plane, z 0.55 m, and the top, 2.55 m,
  inside its 3 m plan; the stream falling through counts too, a steady share),
  as a share of the coal fed so far: a hopper that passes what it is fed holds a steady share,
  one that blocks holds a growing one;
* the spread across the hopper: the standard deviation of the held coal's y (across the
  1401 belt) and the share of it beyond the outlet's +-0.5 m, over the 45 deg side walls.

Figures over the run: the held-up share at the end and its growth rate in the second half,
the outflow onto 1401 against the feed (t/h per metre of outlet) over the second half and
over the last ``LATE`` s (the stream takes longer to reach the outlet in 3D: the second
half's mean holds its arrival), the spread, and the impact energy by wall.
``report RUNS...``: each design over its seeds (mean +- standard error).
Geometry: meshes/hopper_1401/hopper_1401.md.
"""

import csv
import json
import time
from pathlib import Path

import numpy as np

from ..calibration.trials import Spread
from .study import log_progress, seeded_scene, study_main

DESIGNS = {"3d": "config/scenes/hopper_1401.yaml", "2d": "config/scenes/hopper_1401_2d.yaml"}
WIDTH = {"3d": 1.0, "2d": 0.3}
"""Width [m] across the outlet that each design's feed covers (per-metre figures)."""
OUTLET_Z, TOP_Z, HALF_PLAN, OUTLET_HALF = 0.55, 2.55, 1.5, 0.5
"""The hopper's outlet plane and top [m] (hopper_1401.md: 1.0 m of 45 deg walls under 1.0 m
of vertical ones), its top's half-width in plan and the outlet's half-width."""
EVERY = 0.25
LATE = 1.5
"""The closing span [s] of the late outflow."""


class HoldUp:
    """The coal in the hopper after each part: its mass and how it spreads across."""

    def __init__(self):
        self.rows: list[dict] = []

    def __call__(self, twin) -> None:
        p = twin.particles()
        x = p["position"]
        z = x[:, 2]
        inside = (z > OUTLET_Z) & (z <= TOP_Z) & np.all(np.abs(x[:, :2]) <= HALF_PLAN, axis=1)
        m, y = p["mass"][inside], x[inside, 1]
        total = float(m.sum())
        mean = float(np.average(y, weights=m)) if total > 0 else 0.0
        std = float(np.sqrt(np.average((y - mean) ** 2, weights=m))) if total > 0 else 0.0
        beyond = float(m[np.abs(y) > OUTLET_HALF].sum() / total) if total > 0 else 0.0
        fed = float(twin.diagnostics()["inserted_mass"])
        self.rows.append(
            {"time_s": twin.time, "held_kg": total, "fed_kg": fed, "y_std_m": std,
             "beyond_outlet_share": beyond}
        )  # fmt: skip


def late_outflow(flows_csv: Path, after: float) -> float:
    """Mass flow [t/h] through every outlet after ``after`` s, from a run's flows.csv (the
    outlets' cumulative masses per part)."""
    with open(flows_csv) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time_s"]) for r in rows])
    mass = np.array([sum(float(v) for k, v in r.items() if k.endswith("_kg")) for r in rows])
    start = int(np.searchsorted(t, after - 1e-9))
    start = min(max(start - 1, 0), len(t) - 2)  # from the part that ends at ``after``
    return float((mass[-1] - mass[start]) / (t[-1] - t[start]) * 3.6)


def run(design: str, seed: int, duration: float, device: str, out: Path) -> dict:
    """One design with one feed seed (module docstring); returns its figures."""
    from ..offline import run_offline
    from ..twin import Twin

    path = Path(DESIGNS[design])
    scene = seeded_scene(path, seed)
    twin = Twin(scene, device=device)
    hold = HoldUp()
    start = time.perf_counter()
    summary = run_offline(
        twin, path, duration, device, EVERY, out, duration / 2, progress=log_progress, on_part=hold
    )
    rows = hold.rows
    late = [r for r in rows if r["time_s"] >= duration / 2 - 1e-9]
    t = np.array([r["time_s"] for r in late])
    held = np.array([r["held_kg"] for r in late])
    growth = float(np.polyfit(t, held, 1)[0]) if len(t) > 1 else 0.0
    fed = np.array([r["fed_kg"] for r in late])
    feed = float(np.polyfit(t, fed, 1)[0]) if len(t) > 1 else 0.0
    width = WIDTH[design]
    result = {
        "design": design,
        "seed": seed,
        "device": device,
        "duration_s": duration,
        "wall_s": time.perf_counter() - start,
        "held_share_end": rows[-1]["held_kg"] / max(rows[-1]["fed_kg"], 1e-9),
        "held_growth_share_of_feed": growth / max(feed, 1e-9),
        "feed_t_per_h_per_m": 3.6 * feed / width,
        "outflow_t_per_h_per_m": sum(summary["run"]["outlet_t_per_h"].values()) / width,
        "late_outflow_t_per_h_per_m": late_outflow(out / "flows.csv", duration - LATE) / width,
        "held_kg_per_m_end": rows[-1]["held_kg"] / width,
        "y_std_m": float(np.mean([r["y_std_m"] for r in late])),
        "beyond_outlet_share": float(np.mean([r["beyond_outlet_share"] for r in late])),
        "wall_impact_energy_J": {
            w: v["impact_energy_J"] for w, v in summary["run"]["walls"].items()
        },
        "anomalies": summary["run"]["anomalies"],
        "series": rows,
    }
    (out / "figures.json").write_text(json.dumps(result, indent=2))
    return result


FIGURES = (
    "held_share_end",
    "held_growth_share_of_feed",
    "feed_t_per_h_per_m",
    "outflow_t_per_h_per_m",
    "late_outflow_t_per_h_per_m",
    "held_kg_per_m_end",
    "y_std_m",
    "beyond_outlet_share",
)


def write_report(runs: list[dict]) -> str:
    """Each design over its seeds, one row a figure."""
    designs = [d for d in DESIGNS if any(r["design"] == d for r in runs)]
    by = {d: [r for r in runs if r["design"] == d] for d in designs}
    lines = [
        "| figure | " + " | ".join(f"{d} ({len(by[d])} seeds)" for d in designs) + " |",
        "|---|" + "---|" * len(designs),
    ]
    for k in FIGURES:
        cells = [Spread([r[k] for r in by[d]]).text() for d in designs]
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    walls = sorted({w for r in runs for w in r["wall_impact_energy_J"]})
    for w in walls:
        cells = [
            Spread([r["wall_impact_energy_J"].get(w, 0.0) for r in by[d]]).text() for d in designs
        ]
        lines.append(f"| impact energy on {w} [J] | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    options = {"--duration": (8.0, "simulated s")}
    return study_main(
        argv, __spec__.name, __doc__, DESIGNS, options, run, ("design", *FIGURES), write_report
    )


if __name__ == "__main__":
    raise SystemExit(main())
