"""The table of docs/reports/plants/README.md from each plant's summary.json (what
tools/plant_maps.sh leaves there): span, outlets, anomalies, the peak patch and the wear hot
spot, and links to the pictures. Prints markdown.

Usage: python tools/plant_table.py [docs/reports/plants]
"""

import json
import sys
from pathlib import Path

SCENES = ("chute_633", "chute_633_option1", "chute_633_option2", "roll_feeder",
          "roll_feeder_deflectors", "chute_1004", "hopper_1401", "hopper_1401_2d",
          "chute_886")  # fmt: skip
PICTURES = ("energy_map", "wear_map", "unwrapped_impact_power", "unwrapped_wear_rate")


def _at(value: float, centre) -> str:
    return (
        f"{value:.0f}"
        if centre is None
        else f"{value:.4g} at ({', '.join(f'{c:.2f}' for c in centre)})"
    )


def row(folder: Path) -> str:
    s = json.loads((folder / "summary.json").read_text())
    a = s["anomalies"]
    span = "-".join(f"{t:.1f}" for t in s["summary_span_s"])
    out = ", ".join(f"{k} {v:.0f}" for k, v in s["outlet_t_per_h"].items())
    odd = f"{a['deep_overlaps']}, {a['implausible_impacts']}, {a['dropped_wall_contacts']}"
    peak = _at(s.get("peak_impact_power_W_per_m2", 0.0), s.get("peak_impact_power_centre_m"))
    hot = s.get("wear_hot_spot_mm_per_year", 0.0)
    hot = f"{hot:.2f} at ({', '.join(f'{c:.2f}' for c in s['wear_hot_spot_centre_m'])})"
    links = " ".join(f"[{p}]({folder.name}/{p}.png)" for p in PICTURES if p in s["files"])
    cells = [folder.name, span, out, f"{a['lost_kg']:.2f}", odd, peak, hot, links]
    return "| " + " | ".join(cells) + " |"


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else "docs/reports/plants")
    print(
        "| scene | span [s] | out [t/h] | lost [kg] | deep overlaps, implausible impacts,"
        " dropped contacts | peak impact power [W/m^2] at (x, y, z) [m] | wear hot spot"
        " [mm/year] at [m] | pictures |"
    )
    print("|---" * 8 + "|")
    for scene in SCENES:
        if (root / scene / "summary.json").exists():
            print(row(root / scene))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
