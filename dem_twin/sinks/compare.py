"""``dem-twin compare RUN_A RUN_B [...]``: designs side by side from their run folders.

Reads each run's summary.json, grids.npz and wear.npz (written by ``dem-twin run --out``) and
writes a markdown report with tables (total and peak impact energy, hot spots, wear hot
spot, microphone levels, outlet mass flow; impact energy and shear work per wall) and one
PNG per run and map (energy and wear on the geometry, on a shared colour scale so the designs
compare by eye).
"""

import argparse
import json
from pathlib import Path

import numpy as np

from ..helptext import first_paragraph
from .plots import ke_profile_plot, wall_map


def _load(run: Path) -> dict:
    summary = json.loads((run / "summary.json").read_text())
    wear = np.load(run / "wear.npz")
    return {
        "name": run.name,
        "summary": summary,
        "triangles": wear["triangles"],
        "energy_density": wear["tri_impact_energy"] / wear["areas"],
        "wear": wear["archard_mm_per_year"] + wear["finnie_mm_per_year"],
    }


def _fmt(value, digits=3) -> str:
    if value is None:
        return "-"
    if isinstance(value, list | tuple):
        return "(" + ", ".join(f"{v:.2f}" for v in value) + ")"
    return f"{value:.{digits}g}"


def compare(runs: list[Path], out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    data = [_load(r) for r in runs]
    mics = sorted({m for d in data for m in d["summary"].get("sound_levels_dB", {})})
    outlets = sorted({o for d in data for o in d["summary"].get("outlet_kg", {})})
    walls = list(dict.fromkeys(w for d in data for w in d["summary"].get("walls", {})))
    header = [
        "run",
        "simulated [s]",
        "total impact energy [J]",
        "peak cell [J]",
        "peak cell centre [m]",
        "wear hot spot [mm/year]",
        "wear hot spot centre [m]",
    ]
    header += [f"{m} [dB]" for m in mics] + [f"{o} [t/h]" for o in outlets]
    lines = [
        "# Design comparison",
        "",
        "Command: `dem-twin compare " + " ".join(str(r) for r in runs) + "`",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    for d in data:
        s = d["summary"]
        row = [
            d["name"],
            _fmt(s["simulated_s"]),
            _fmt(s.get("total_impact_energy_J")),
            _fmt(s.get("peak_cell_energy_J")),
            _fmt(s.get("peak_cell_centre_m")),
            _fmt(s.get("wear_hot_spot_mm_per_year")),
            _fmt(s.get("wear_hot_spot_centre_m")),
        ]
        row += [_fmt(s.get("sound_levels_dB", {}).get(m), 4) for m in mics]
        row += [_fmt(s.get("outlet_t_per_h", {}).get(o)) for o in outlets]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    if walls:
        lines += [
            "Per wall, impact energy / shear work [J]:",
            "",
            "| run | " + " | ".join(walls) + " |",
            "|" + "---|" * (len(walls) + 1),
        ]
        for d in data:
            per = d["summary"].get("walls", {})
            cells = [
                f"{_fmt(per[w]['impact_energy_J'])} / {_fmt(per[w]['shear_work_J'])}"
                if w in per
                else "-"
                for w in walls
            ]
            lines.append(f"| {d['name']} | " + " | ".join(cells) + " |")
        lines.append("")
    for key, label in (
        ("energy_density", "impact energy [J/m^2]"),
        ("wear", "wear rate [mm/year]"),
    ):
        vmax = max(float(d[key].max()) for d in data)
        for d in data:
            png = out / f"{d['name']}_{key}.png"
            wall_map(d["triangles"], d[key], label, png, f"{d['name']}: {label}", vmax=vmax)
            lines.append(f"![{d['name']} {key}]({png.name})")
        lines.append("")
    profiles = {r.name: r / "ke_profile.csv" for r in runs if (r / "ke_profile.csv").exists()}
    if profiles:
        ke_profile_plot(profiles, out / "ke_profile.png")
        lines += ["Mean kinetic energy per particle against height:", "", "![ke](ke_profile.png)"]
    report = out / "comparison.md"
    report.write_text("\n".join(lines) + "\n")
    return report


def compare_main(argv) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin compare", description=first_paragraph(__doc__))
    parser.add_argument("runs", nargs="+", type=Path, help="run folders (dem-twin run --out)")
    parser.add_argument("--out", type=Path, default=Path("comparison"))
    args = parser.parse_args(argv)
    if len(args.runs) < 2:
        parser.error("compare needs at least two runs")
    print(compare(args.runs, args.out))
    return 0
