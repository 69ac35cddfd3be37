"""Markdown tables of a study's designs over their feed seeds: each figure as mean +- standard
error (and the seed-to-seed spread), each design against the base design (the change, and
whether it is larger than the seeds' spread)."""

import math
from collections.abc import Callable

from ..calibration.trials import Spread, t95


def cell(spread: Spread) -> str:
    """A figure over seeds (NaN values left out; ``-`` when none is left)."""
    values = [v for v in spread.values if not math.isnan(v)]
    if not values:
        return "-"
    return Spread(values).text() if len(values) > 1 else f"{values[0]:.3g}"


NOT_RELATIVE = ("[dB]", "[s", "[m]", "[mm]")
"""Units of figures whose change is not given as a share: levels, times, places."""


def against(option: Spread, base: Spread, relative: bool = True) -> str:
    """The change from ``base`` to ``option``, relative (where ``relative`` and the base is
    positive), and whether the means differ by more than their 95 % interval (Welch). Where one
    side has a single seed, that run is judged against the other's 95 % prediction interval
    for one more run (``mean +- t95 s sqrt(1 + 1/n)``: the single run taken to scatter as the
    other's seeds do); where both have one, not judged. NaN values (a run cut off before the
    figure, a microphone that heard nothing) are left out, as ``cell`` leaves them out."""
    option, base = (Spread([v for v in s.values if not math.isnan(v)]) for s in (option, base))
    if option.count == 0 or base.count == 0:
        return "-"
    change = option.mean - base.mean
    single, seeds = sorted((option, base), key=lambda s: s.count)
    if seeds.count < 2:
        verdict = "one seed: no spread to judge it by"
    elif single.count == 1:
        reach = t95(seeds.count) * seeds.std * math.sqrt(1.0 + 1.0 / seeds.count)
        wide = "larger than" if abs(change) > reach else "within"
        verdict = f"{wide} the spread (one seed against {seeds.count})"
    elif option.differs_from(base):
        verdict = "larger than the spread"
    else:
        verdict = "within the spread"
    share = f" ({100 * change / base.mean:+.0f} %)" if relative and base.mean > 0 else ""
    return f"{change:+.3g}{share}, {verdict}"


def by_design(runs: list[dict], base: str) -> dict[str, list[dict]]:
    """The runs grouped by their ``design``, the base design first."""
    designs = sorted({r["design"] for r in runs}, key=lambda d: (d != base, d))
    return {d: [r for r in runs if r["design"] == d] for d in designs}


def _number(value) -> float:
    """A figure as a float, NaN where a run has none (None: a microphone that heard nothing,
    a patch map with no impact)."""
    return math.nan if value is None else float(value)


def design_table(
    by: dict[str, list[dict]], rows: tuple[tuple[str, Callable[[dict], float]], ...], base: str
) -> list[str]:
    """Markdown lines: one row per (name, getter) figure, a column per design and one per
    design against ``base``."""
    others = [d for d in by if d != base] if base in by else []
    header = ["figure", *by, *(f"{d} against {base.replace('_', ' ')}" for d in others)]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for name, get in rows:
        spreads = {d: Spread([_number(get(r)) for r in rs]) for d, rs in by.items()}
        cells = [cell(s) for s in spreads.values()]
        if base in spreads:
            relative = not any(unit in name for unit in NOT_RELATIVE)
            cells += [against(spreads[d], spreads[base], relative) for d in others]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def anomaly_line(runs: list[dict]) -> str:
    """The runs' anomalies summed, as one sentence."""
    anomalies = [r["anomalies"] for r in runs]
    return (
        "Anomalies over the runs: lost "
        f"{sum(a['lost_kg'] for a in anomalies):.3g} kg, "
        f"{sum(a['dropped_wall_contacts'] for a in anomalies)} dropped wall contacts, "
        f"{sum(a['deep_overlaps'] for a in anomalies)} deep overlaps, "
        f"{sum(a['implausible_impacts'] for a in anomalies)} implausible impacts, "
        f"{sum(a['list_overflows'] for a in anomalies)} contact-list overflows (grown)."
    )


def devices(by: dict[str, list[dict]]) -> str:
    """The devices the runs ran on; where there are several, which ran where."""
    where: dict[str, list[str]] = {}
    for design, runs in by.items():
        for r in runs:
            where.setdefault(r["device"], []).append(f"{design} seed {r['seed']}")
    if len(where) == 1:
        return next(iter(where))
    return (
        " and ".join(where)
        + " ("
        + "; ".join(f"{d}: {', '.join(w)}" for d, w in where.items())
        + ")"
    )


def page_head(title: str, runs: list[dict], by: dict[str, list[dict]], base: str, note=""):
    """Markdown lines opening a study's report: the title, then what each run was (span,
    device, figures' span, seeds per design, ``note``), how to read the cells against
    ``base`` and each run's wall time."""
    first = runs[0]
    seeds = "; ".join(f"{d} {sorted(r['seed'] for r in rs)}" for d, rs in by.items())
    return [
        f"# {title}",
        "",
        f"Each run: {first['duration_s']:g} s simulated on {devices(by)}, figures over "
        f"{first['steady_after_s']:g}-{first['duration_s']:g} s; seeds {seeds}.{note} Cells: "
        "mean +- standard error (s: seed-to-seed standard deviation); against "
        f"{base.replace('_', ' ')}: the change and whether it is larger than the seeds' "
        "spread. Wall time per run: " + ", ".join(f"{r['wall_s']:.0f}" for r in runs) + " s.",
        "",
    ]
