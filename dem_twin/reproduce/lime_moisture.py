"""Why dry lime strikes the 633 chute harder than wet lime (the sweep's +38 % at 0 against
2.5 wt %, docs/reports/sweep_633/), when a liquid bridge's force on a 50 mm lump is under 1 %
of its weight.

``run CASE``: the 633 chute as built with one feed seed, the lime at the case's moisture:

* ``dry``: 0 wt % (no liquid, no bridges);
* ``wet_2.5`` and ``wet_5``: 2.5 and 5 wt % (the shipped scene), bridges with water's
  surface tension;
* ``wet_5_no_force``: 5 wt % with a surface tension of 1e-9 N/m: the same liquid, the same
  bridges formed and broken on the same schedule (rupture distances depend on the volume
  only), but no force from them.

If ``wet_5_no_force`` strikes like ``dry``, the bridges' force is what lowers the energy; if
like ``wet_5``, something else that comes with the liquid does. Figures over the steady span
(after ``--steady-after``): impact energy and impacts by wall, the chute's walls in all, and
the energy per impact. ``report RUNS...``: each case over its seeds (mean +- standard error).
"""

import json
import time
from dataclasses import replace
from pathlib import Path

from ..calibration.trials import Spread
from .study import log_progress, run_record, seeded_scene, study_main

SCENE = "config/scenes/chute_633.yaml"
CASES = {
    "dry": (0.0, None),
    "wet_2.5": (2.5, None),
    "wet_5": (5.0, None),
    "wet_5_no_force": (5.0, 1.0e-9),
}
"""Case: (lime moisture [wt %], surface tension [N/m] or None for the scene's)."""


def run(case: str, seed: int, duration: float, steady_after: float, device: str, out: Path):
    """One case with one feed seed (module docstring); returns its figures."""
    from ..offline import run_offline
    from ..twin import Twin

    moisture, tension = CASES[case]
    scene = seeded_scene(SCENE, seed, {"lime": moisture})
    if tension is not None:
        scene.liquid = replace(scene.liquid, surface_tension=tension)
    twin = Twin(scene, device=device)
    start = time.perf_counter()
    summary = run_offline(
        twin, Path(SCENE), duration, device, 0.5, out, steady_after, progress=log_progress
    )
    walls = summary["run"]["walls"]
    chute = [w.name for w in scene.walls if w.kind == "mesh"]
    energy = sum(walls[w]["impact_energy_J"] for w in chute)
    impacts = sum(walls[w]["impacts"] for w in chute)
    result = {
        "case": case,
        "moisture_wt_pct": moisture,
        "surface_tension_N_m": scene.liquid.surface_tension,
        **run_record(seed, device, duration, steady_after, start),
        "chute_impact_energy_J": energy,
        "chute_impacts": impacts,
        "chute_energy_per_impact_mJ": 1000.0 * energy / max(impacts, 1),
        "walls": walls,
        "outlet_t_per_h": summary["run"]["outlet_t_per_h"],
        "anomalies": summary["run"]["anomalies"],
    }
    (out / "figures.json").write_text(json.dumps(result, indent=2))
    return result


FIGURES = ("chute_impact_energy_J", "chute_impacts", "chute_energy_per_impact_mJ")


def write_report(runs: list[dict]) -> str:
    """Each case over its seeds: the chute's figures, then each wall's impact energy."""
    cases = [c for c in CASES if any(r["case"] == c for r in runs)]
    by_case = {c: [r for r in runs if r["case"] == c] for c in cases}
    lines = [
        "| case | seeds | " + " | ".join(FIGURES) + " |",
        "|---|---|" + "---|" * len(FIGURES),
    ]
    for c in cases:
        cells = [Spread([r[k] for r in by_case[c]]).text() for k in FIGURES]
        lines.append(f"| {c} | {len(by_case[c])} | " + " | ".join(cells) + " |")
    walls = sorted(runs[0]["walls"])
    lines += ["", "| wall | " + " | ".join(cases) + " |", "|---|" + "---|" * len(cases)]
    for w in walls:
        cells = [
            Spread([r["walls"][w]["impact_energy_J"] for r in by_case[c]]).text() for c in cases
        ]
        lines.append(f"| {w} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    options = {
        "--duration": (6.0, "simulated s"),
        "--steady-after": (3.5, "figures cover the time after this [s]"),
    }
    return study_main(
        argv, __spec__.name, __doc__, CASES, options, run, ("case", *FIGURES), write_report
    )


if __name__ == "__main__":
    raise SystemExit(main())
