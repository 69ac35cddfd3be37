"""The outputs of a sweep (``dem-twin sweep``): ``table.csv``, one row per case, and
``sweep.md`` with that table and one plot per key figure, each figure against the last
numeric variant axis, one line per combination of the other axes."""

import csv
from pathlib import Path

import numpy as np

from .plots import plt  # off-screen backend

UNITS = {"moisture": "wt %", "belt_speed": "m/s", "feed_rate": "t/h"}
STYLES = ("-", "--", ":", "-.")
VARIANT_AXES = ("design", "material", "moisture", "belt_speed", "feed_rate")
"""A case's labels that are the sweep's variants (an ensemble's members add others)."""

FIGURES = (
    ("peak_cell_energy_J", "peak cell impact energy [J]"),
    ("total_impact_energy_J", "total impact energy [J]"),
    ("wear_hot_spot_mm_per_year", "wear hot spot [mm/year]"),
)


def columns(records: list[dict]) -> list[str]:
    axes = list(dict.fromkeys(a for r in records for a in r["labels"]))
    keys = list(dict.fromkeys(k for r in records for k in r.get("figures", {})))
    return ["case", *axes, "status", *keys, "wall_s", "device", "error"]


def write_table(records: list[dict], path: Path) -> None:
    header = columns(records)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, header)
        writer.writeheader()
        for r in records:
            row = {"case": r["case"], **r["labels"], **r.get("figures", {})}
            row.update(status=r["status"], wall_s=r.get("wall_s"), device=r.get("device"))
            row["error"] = r.get("error", "")
            writer.writerow(row)


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def plotted_figures(records: list[dict]) -> list[tuple[str, str]]:
    """The figures to plot: the fixed ones, then each wall's impact energy, microphone's level
    and outlet's flow."""
    keys = list(dict.fromkeys(k for r in records for k in r.get("figures", {})))
    fixed = {k for k, _ in FIGURES}
    extra = [
        (k, f"impact energy on {k.removesuffix('_impact_energy_J')} [J]")
        for k in keys
        if k.endswith("_impact_energy_J") and k not in fixed
    ]
    extra += [(k, k.replace("_dB", " [dB]")) for k in keys if k.endswith("_dB")]
    extra += [(k, k.replace("_t_per_h", " [t/h]")) for k in keys if k.endswith("_t_per_h")]
    return [*FIGURES, *extra]


def _value(axis: str, value) -> str:
    unit = UNITS.get(axis)
    return f"{axis.replace('_', ' ')} {value}" + (f" {unit}" if unit else "")


def plot(records: list[dict], key: str, label: str, path: Path) -> bool:
    """``key`` of the finished cases against the last numeric variant axis; an ensemble's
    members of one combination as their mean with their spread (1 s) as error bars; False if
    nothing to plot."""
    ok = [r for r in records if r["status"] == "ok" and r["figures"].get(key) is not None]
    if not ok:
        return False
    axes = [a for a in ok[0]["labels"] if a in VARIANT_AXES]
    points: dict[tuple, list] = {}  # the variants' values: the members' figures
    for r in ok:
        points.setdefault(tuple(r["labels"][a] for a in axes), []).append(r["figures"][key])
    mean = {k: float(np.mean(v)) for k, v in points.items()}
    spread = {k: float(np.std(v, ddof=1)) if len(v) > 1 else 0.0 for k, v in points.items()}
    numeric = [a for a in axes if isinstance(ok[0]["labels"][a], int | float)]
    fig, ax = plt.subplots(figsize=(8.0, 4.0))
    if numeric:
        x = axes.index(numeric[-1])
        others = [a for k, a in enumerate(axes) if k != x]
        lines: dict[tuple, list] = {}
        for point in points:
            lines.setdefault(point[:x] + point[x + 1 :], []).append(point)
        # Colour by the first other axis (the design), line style by the rest.
        firsts = list(dict.fromkeys(g[0] for g in lines)) if others else []
        rests = list(dict.fromkeys(g[1:] for g in lines))
        for group, row in lines.items():
            row.sort(key=lambda p: p[x])
            name = ", ".join(_value(a, v) for a, v in zip(others, group, strict=True))
            ax.errorbar(
                [p[x] for p in row],
                [mean[p] for p in row],
                yerr=[spread[p] for p in row],
                marker="o",
                capsize=3,
                color=f"C{firsts.index(group[0]) % 10}" if others else "C0",
                linestyle=STYLES[rests.index(group[1:]) % len(STYLES)],
                label=name or key,
            )
        unit = UNITS.get(axes[x])
        ax.set_xlabel(axes[x].replace("_", " ") + (f" [{unit}]" if unit else ""))
    else:  # named axes only: one bar per combination
        names = ["_".join(map(str, p)) for p in points]
        ax.bar(range(len(points)), list(mean.values()), yerr=list(spread.values()), capsize=3)
        ax.set_xticks(range(len(points)), names, rotation=30, ha="right")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
    if numeric and len(ax.get_lines()) > 1:
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def write_report(spec, records: list[dict], out: Path, extra: list[str] = ()) -> Path:
    """``sweep.md`` (table, plots, the ``extra`` lines, failures) and the plots' PNGs in
    ``out``."""
    header = [c for c in columns(records) if c not in ("error",)]
    ok = sum(r["status"] == "ok" for r in records)
    wall = sum(r.get("wall_s") or 0.0 for r in records)
    devices = sorted({str(r.get("device")) for r in records if r.get("device")})
    lines = [
        f"# Sweep {spec.name}",
        "",
        f"{ok}/{len(records)} cases finished; {spec.duration:g} s simulated each, figures "
        f"after {spec.steady_after:g} s; {wall:.0f} s of case wall time in all on "
        f"{', '.join(devices) or '-'}. Table: table.csv.",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
    ]
    for r in records:
        values = {"case": r["case"], **r["labels"], **r.get("figures", {}), **r}
        lines.append("| " + " | ".join(_cell(values.get(c)) for c in header) + " |")
    lines.append("")
    for key, label in plotted_figures(records):
        png = out / f"{key}.png"
        if plot(records, key, label, png):
            lines += [f"![{label}]({png.name})", ""]
    lines += list(extra)
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        lines += ["Failed cases:", ""]
        lines += [f"- {r['case']}: {r.get('error')}" for r in failed]
        lines.append("")
    report = out / "sweep.md"
    report.write_text("\n".join(lines))
    return report
