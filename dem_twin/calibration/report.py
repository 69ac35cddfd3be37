"""``dem-twin repose-report``: the seed's repose validation, measured automatically.

Runs the seed's friction grid (Tables 3 and 5: particle-particle sliding friction 0.2-0.5 x
particle-wall 0.1-0.6, 10 mm glass in the slot with a shelf) and diameter series (Table 6:
1-10 mm at 0.4 / 0.6), fits the exponents of Zhou et al.'s correlation
``angle = C mu_pp^a mu_pw^b d^c`` by least squares in log space and compares them with
a = 0.27, b = 0.22, c = -0.2. Writes a markdown report, a CSV of every heap and a PNG.
(The correlation's C depends on unstated units and set-up: only the trends are compared;
the seed's Tables 3 and 6 disagree in absolute value for the same case.)
"""

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np
import yaml

from .heap import build_heap, load_heap_spec

SEED_TABLE5 = {  # seed Table 5: simulated angle [deg] by mu_pw (rows) and mu_pp (columns)
    0.1: (16, 17.8, 20.4, 21),
    0.2: (18.2, 19.8, 22, 23.5),
    0.3: (19.7, 22.4, 24, 26),
    0.4: (21.3, 24.6, 26.3, 27.2),
    0.5: (22.4, 25, 26.8, 28.7),
}
SEED_TABLE6 = {
    1: 32.6,
    2: 28.6,
    3: 26.8,
    4: 25.2,
    5: 24.6,
    6: 24,
    7: 23.2,
    8: 22.3,
    9: 22.4,
    10: 21,
}
MU_PP = (0.2, 0.3, 0.4, 0.5)
MU_PW = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
DIAMETERS_MM = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10)


def _case(base, mu_pp, mu_pw, d_mm):
    spec = load_heap_spec(base)
    spec.material = {**spec.material, "friction": mu_pp}
    spec.particle_wall = {**spec.particle_wall, "friction": mu_pw}
    d = d_mm / 1000.0
    spec.size = {"distribution": "uniform", "min": 0.9 * d, "max": 1.1 * d}
    return spec


def fit_exponents(rows):
    """Least squares of log(angle) on log(mu_pp), log(mu_pw), log(d): (C, a, b, c)."""
    a = np.array([[1.0, np.log(r["mu_pp"]), np.log(r["mu_pw"]), np.log(r["d_mm"])] for r in rows])
    y = np.log([r["angle_deg"] for r in rows])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    return float(np.exp(coef[0])), float(coef[1]), float(coef[2]), float(coef[3])


def run_report(base: Path, out: Path, particles: int, device: str, quick: bool) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    mu_pp, mu_pw = (MU_PP[::3], MU_PW[::2]) if quick else (MU_PP, MU_PW)
    diameters = DIAMETERS_MM[::3] if quick else DIAMETERS_MM
    cases = [(a, b, 10) for a in mu_pp for b in mu_pw]
    cases += [(0.4, 0.6, d) for d in diameters if d != 10]
    rows = []
    start = time.perf_counter()
    for a, b, d in cases:
        spec = _case(base, a, b, d)
        spec.particles = particles
        r = build_heap(spec, out / "work", device)
        rows.append(
            {
                "mu_pp": a,
                "mu_pw": b,
                "d_mm": d,
                "angle_deg": r.fit.angle,
                "uncertainty_deg": r.fit.uncertainty,
                "wall_s": r.wall_s,
            }
        )
        print(json.dumps(rows[-1]), flush=True)
    total = time.perf_counter() - start
    with open(out / "repose_grid.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return summarise(rows, base, out, particles, device, total)


def summarise(rows, base: Path, out: Path, particles: int, device: str, wall_s: float) -> dict:
    """Fit the exponents and write the markdown and PNG (from fresh rows or the CSV)."""
    grid = [r for r in rows if r["d_mm"] == 10]
    series = [r for r in rows if r["mu_pp"] == 0.4 and r["mu_pw"] == 0.6]
    c_f, a_exp, b_exp, _ = fit_exponents(grid)
    # Below mu_pw = 0.3 the first layer slides off the shelf (its top is wall material too):
    # the heap collapses rather than following a power law. Fit again without those rows.
    firm = [r for r in grid if r["mu_pw"] >= 0.3]
    _, a_firm, b_firm, _ = fit_exponents(firm) if len(firm) > 3 else (0, *(2 * [np.nan]), 0)
    _, _, _, c_exp = fit_exponents(series) if len(series) > 2 else (0, 0, 0, float("nan"))
    summary = {
        "a_mu_pp": a_exp,
        "b_mu_pw": b_exp,
        "c_d": c_exp,
        "C": c_f,
        "a_mu_pp_firm_base": a_firm,
        "b_mu_pw_firm_base": b_firm,
        "heaps": len(rows),
        "particles": particles,
        "device": device,
        "wall_s": wall_s,
    }
    _plot(grid, series, out / "repose_validation.png")
    _markdown(rows, summary, out / "repose_validation.md", base)
    return summary


def _plot(grid, series, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    for k, a in enumerate(sorted({r["mu_pp"] for r in grid})):
        rows = sorted((r for r in grid if r["mu_pp"] == a), key=lambda r: r["mu_pw"])
        x = [r["mu_pw"] for r in rows]
        ax1.errorbar(
            x,
            [r["angle_deg"] for r in rows],
            [r["uncertainty_deg"] for r in rows],
            marker="o",
            capsize=3,
            color=f"C{k}",
            label=f"ours, mu_pp {a}",
        )
        col = MU_PP.index(a) if a in MU_PP else None
        if col is not None:
            seed = sorted(SEED_TABLE5)
            ax1.plot(
                seed,
                [SEED_TABLE5[b][col] for b in seed],
                "--",
                color=f"C{k}",
                alpha=0.6,
                label=f"seed Table 5, mu_pp {a}",
            )
    ax1.set_xlabel("particle-wall sliding friction")
    ax1.set_ylabel("angle of repose [deg]")
    ax1.legend(fontsize=7)
    if series:
        rows = sorted(series, key=lambda r: r["d_mm"])
        ax2.errorbar(
            [r["d_mm"] for r in rows],
            [r["angle_deg"] for r in rows],
            [r["uncertainty_deg"] for r in rows],
            marker="o",
            capsize=3,
            label="ours",
        )
        ax2.plot(list(SEED_TABLE6), list(SEED_TABLE6.values()), "--", label="seed Table 6")
        ax2.set_xlabel("particle diameter [mm]")
        ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _markdown(rows, s, path, base):
    spec = yaml.safe_dump(yaml.safe_load(Path(base).read_text()), sort_keys=False)
    lines = [
        "# Angle of repose validation (seed section 5, Zhou et al.)",
        "",
        f"{s['heaps']} heaps of {s['particles']} particles on {s['device']}, "
        f"{s['wall_s']:.0f} s wall time. Command: "
        f"`dem-twin repose-report --particles {s['particles']}`.",
        "",
        "| exponent | ours, whole grid | ours, mu_pw >= 0.3 | Zhou et al. |",
        "|---|---|---|---|",
        f"| mu_pp (a) | {s['a_mu_pp']:.3f} | {s['a_mu_pp_firm_base']:.3f} | 0.27 |",
        f"| mu_pw (b) | {s['b_mu_pw']:.3f} | {s['b_mu_pw_firm_base']:.3f} | 0.22 |",
        f"| d (c), 1-10 mm at 0.4 / 0.6 | {s['c_d']:.3f} | | -0.2 |",
        "",
        "Below mu_pw = 0.3 the heap's first layer slides off the shelf, whose top is wall "
        "material too, and the heap collapses instead of following the power law; the middle "
        "column fits the grid without those rows. Angles are fitted on both flanks of the "
        "free surface (`dem_twin/calibration/fit.py`); +- is one sigma.",
        "",
        "![grid and series](repose_validation.png)",
        "",
        "| mu_pp | mu_pw | d [mm] | angle [deg] | +- [deg] | wall [s] |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['mu_pp']} | {r['mu_pw']} | {r['d_mm']} | {r['angle_deg']:.1f} | "
        f"{r['uncertainty_deg']:.1f} | {r['wall_s']:.0f} |"
        for r in rows
    ]
    lines += ["", "Base case (friction and size varied per row):", "", "```yaml", spec, "```"]
    path.write_text("\n".join(lines) + "\n")


def report_main(argv) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin repose-report", description=__doc__)
    parser.add_argument("--base", default="config/repose/zhou_glass_10mm.yaml")
    parser.add_argument("--out", default="docs/validation")
    parser.add_argument("--particles", type=int, default=2000)
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--quick", action="store_true", help="a 2 x 3 grid and 4 sizes")
    parser.add_argument(
        "--from-csv",
        action="store_true",
        help="rewrite the report from OUT/repose_grid.csv (no new heaps)",
    )
    args = parser.parse_args(argv)
    if args.from_csv:
        with open(Path(args.out) / "repose_grid.csv") as f:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
        for r in rows:
            r["d_mm"] = int(r["d_mm"])
        wall = sum(r["wall_s"] for r in rows)
        summary = summarise(
            rows, Path(args.base), Path(args.out), args.particles, args.device, wall
        )
        print(json.dumps(summary, indent=2))
        return 0
    summary = run_report(Path(args.base), Path(args.out), args.particles, args.device, args.quick)
    print(json.dumps(summary, indent=2))
    return 0
