"""The outputs of a sweep (``dem-twin sweep``): ``table.csv``, one row per case, and
``sweep.md`` with that table and one plot per key figure, each figure against the last
numeric variant axis, one line per combination of the other axes."""

import csv
from pathlib import Path

from .plots import plt  # off-screen backend

UNITS = {"moisture": "wt %", "belt_speed": "m/s", "feed_rate": "t/h"}
STYLES = ("-", "--", ":", "-.")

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
    """``key`` of the finished cases against the last numeric axis; False if nothing to plot."""
    ok = [r for r in records if r["status"] == "ok" and r["figures"].get(key) is not None]
    if not ok:
        return False
    axes = list(ok[0]["labels"])
    numeric = [a for a in axes if isinstance(ok[0]["labels"][a], int | float)]
    fig, ax = plt.subplots(figsize=(8.0, 4.0))
    if numeric:
        x_axis = numeric[-1]
        others = [a for a in axes if a != x_axis]
        groups: dict[tuple, list] = {}
        for r in ok:
            groups.setdefault(tuple(r["labels"][a] for a in others), []).append(r)
        # Colour by the first other axis (the design), line style by the rest.
        firsts = list(dict.fromkeys(g[0] for g in groups)) if others else []
        rests = list(dict.fromkeys(g[1:] for g in groups))
        for group, rows in groups.items():
            rows.sort(key=lambda r: r["labels"][x_axis])
            name = ", ".join(_value(a, v) for a, v in zip(others, group, strict=True))
            ax.plot(
                [r["labels"][x_axis] for r in rows],
                [r["figures"][key] for r in rows],
                marker="o",
                color=f"C{firsts.index(group[0]) % 10}" if others else "C0",
                linestyle=STYLES[rests.index(group[1:]) % len(STYLES)],
                label=name or key,
            )
        unit = UNITS.get(x_axis)
        ax.set_xlabel(x_axis.replace("_", " ") + (f" [{unit}]" if unit else ""))
    else:  # named axes only: one bar per case
        ax.bar(range(len(ok)), [r["figures"][key] for r in ok])
        ax.set_xticks(range(len(ok)), [r["case"] for r in ok], rotation=30, ha="right")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
    if numeric and len(ax.get_lines()) > 1:
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def write_report(spec, records: list[dict], out: Path) -> Path:
    """``sweep.md`` (table, plots, failures) and the plots' PNGs in ``out``."""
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
    failed = [r for r in records if r["status"] != "ok"]
    if failed:
        lines += ["Failed cases:", ""]
        lines += [f"- {r['case']}: {r.get('error')}" for r in failed]
        lines.append("")
    report = out / "sweep.md"
    report.write_text("\n".join(lines))
    return report
