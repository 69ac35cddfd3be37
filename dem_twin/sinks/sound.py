"""``dem-twin sound-calibrate``: the virtual microphones' acoustic efficiency from one
measured level, and the levels it then predicts for other runs.

Levels scale as 10 log10(eta) (acoustic power = eta x impact power, core/acoustics.py), so a
run made at any efficiency eta_run is recalibrated after the fact:
``eta = eta_run 10^((L_measured - L_run) / 10)``, and each other run's level becomes
``L + 10 log10(eta / eta_run)``. Runs come from ``dem-twin run --out`` (their summary.json:
mean level per microphone over the steady span, and the efficiency used).
"""

import argparse
import json
import math
from pathlib import Path

from ..core.acoustics import calibrate_efficiency
from ..helptext import first_paragraph


def _level(run: Path, microphone: str | None) -> tuple[float, float, str]:
    summary = json.loads((run / "summary.json").read_text())
    levels = summary.get("sound_levels_dB") or {}
    if not levels:
        raise ValueError(f"{run}: the run has no microphone levels")
    name = microphone or next(iter(levels))
    if levels.get(name) is None:
        raise ValueError(f"{run}: no level for microphone {name!r} (has {sorted(levels)})")
    return float(levels[name]), float(summary["acoustic_efficiency"]), name


def calibrate(reference: Path, measured_db: float, others: dict[Path, float | None], mic=None):
    """Efficiency from ``reference`` at ``measured_db``; predictions for ``others`` (with
    their measured levels, or None). Returns (eta, rows of dicts)."""
    level, eta_run, name = _level(reference, mic)
    # The run's level at unit efficiency is its level less 10 log10(eta_run).
    eta = calibrate_efficiency(measured_db, level - 10.0 * math.log10(eta_run))
    rows = [
        {
            "run": reference.name,
            "microphone": name,
            "predicted_dB": measured_db,
            "measured_dB": measured_db,
            "role": "calibration",
        }
    ]
    for run, measured in others.items():
        lvl, e_run, n = _level(run, mic)
        rows.append(
            {
                "run": run.name,
                "microphone": n,
                "predicted_dB": lvl + 10.0 * math.log10(eta / e_run),
                "measured_dB": measured,
                "role": "prediction",
            }
        )
    return eta, rows


def _parse(item: str) -> tuple[Path, float | None]:
    path, _, value = item.partition("=")
    return Path(path), (float(value) if value else None)


def main(argv) -> int:
    parser = argparse.ArgumentParser(
        prog="dem-twin sound-calibrate", description=first_paragraph(__doc__)
    )
    parser.add_argument("reference", help="RUN=DB: the run folder and its measured level")
    parser.add_argument("others", nargs="*", help="RUN or RUN=DB (measured, to compare)")
    parser.add_argument("--microphone", default=None, help="default: each run's first")
    parser.add_argument("--out", type=Path, default=None, help="write a markdown table here")
    args = parser.parse_args(argv)
    try:
        ref, measured = _parse(args.reference)
        if measured is None:
            parser.error("the reference needs its measured level: RUN=DB")
        eta, rows = calibrate(ref, measured, dict(map(_parse, args.others)), args.microphone)
    except (OSError, ValueError, KeyError) as exc:
        print(f"dem-twin sound-calibrate: {exc}")
        return 2
    lines = [
        f"Calibrated acoustic efficiency: {eta:.3e}",
        "",
        "| run | microphone | role | predicted dB | measured dB | error dB |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        m = r["measured_dB"]
        err = "-" if m is None else f"{r['predicted_dB'] - m:+.1f}"
        lines.append(
            f"| {r['run']} | {r['microphone']} | {r['role']} | {r['predicted_dB']:.1f} | "
            f"{'-' if m is None else f'{m:.1f}'} | {err} |"
        )
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    return 0
