"""``dem-twin calibrate --material NAME --angle DEG``: fit friction (and cohesion) to a
measured angle of repose, and write the material into config/materials.yaml.

The library entry gives the measurable properties (density, stiffness, restitution, sizes,
moisture) and the wall the heap stands on. The search moves one friction level t in [0, 1]
that raises sliding and rolling friction together (particle-particle sliding 0.1 + 0.8 t,
particle-wall sliding 1.25 times that, rolling mu_r 0.02 + 0.28 t), since the heap angle grows
with both. A heap's angle is noisy, so the search regresses all heaps so far (see
``calibrate``) until a plate heap lands within the tolerance of the target. When the material
is wet and the highest friction still falls short, cohesion is raised by doubling the
liquid's surface tension.
"""

import argparse
import datetime
import json
from pathlib import Path

import numpy as np
import yaml

from ..helptext import first_paragraph
from .heap import HeapSpec, build_heap

SLIDING = (0.1, 0.9)
ROLLING = (0.02, 0.30)
WALL_FACTOR = 1.25
"""Particle-wall sliding friction over particle-particle (the seed's pairs: 0.4/0.25,
0.5/0.3, 0.6/0.4)."""


def friction_at(level: float) -> dict:
    mu = SLIDING[0] + (SLIDING[1] - SLIDING[0]) * level
    return {
        "friction": round(mu, 4),
        "rolling_friction": round(ROLLING[0] + (ROLLING[1] - ROLLING[0]) * level, 4),
        "wall_friction": round(min(WALL_FACTOR * mu, 1.0), 4),
    }


def _spec(entry: dict, level: float, tension_scale: float, particles: int) -> HeapSpec:
    f = friction_at(level)
    material = {
        k: entry[k]
        for k in ("density", "youngs_modulus", "poisson_ratio", "restitution", "moisture")
    }
    material.update(friction=f["friction"], rolling_friction=f["rolling_friction"])
    return HeapSpec(
        material=material,
        wall=dict(entry["wall"]),
        size=dict(entry["size"]),
        particle_wall={"friction": f["wall_friction"], "rolling_friction": f["rolling_friction"]},
        method="plate",
        particles=particles,
        liquid={"surface_tension": 0.0728 * tension_scale},
    )


def _solve_level(trials: list[dict], target: float) -> float:
    """Friction level where a straight line through the trials (weighted by their
    uncertainties) reaches the target: a heap's angle is noisy (a few degrees from one
    particle arrangement to the next), so every trial informs the next guess."""
    x = np.array([t["level"] for t in trials])
    y = np.array([t["angle_deg"] for t in trials])
    w = 1.0 / np.maximum([t["uncertainty_deg"] for t in trials], 0.5)
    slope, intercept = np.polyfit(x, y, 1, w=w)
    if slope <= 0:
        return float(np.clip(x[np.argmin(np.abs(y - target))], 0.0, 1.0))
    return float(np.clip((target - intercept) / slope, 0.0, 1.0))


def calibrate(
    entry: dict,
    target: float,
    tolerance: float,
    particles: int,
    workdir: Path,
    device: str = "cpu",
    log=print,
    evaluations: int = 8,
) -> dict:
    """Search the friction level (then cohesion) for ``target`` [deg]; returns the record.

    Three heaps span the friction range; then each new level is where a weighted line
    through all heaps so far meets the target, until a heap lands within the tolerance or
    the evaluations run out (the closest heap is then reported, marked as not within).
    """
    trials = []

    def run(level, scale):
        try:
            fit = build_heap(_spec(entry, level, scale, particles), workdir, device).fit
            angle, sigma = fit.angle, fit.uncertainty
        except ValueError:  # no flank to fit: the material spread flat
            angle, sigma = 0.0, 5.0
        trials.append(
            {"level": level, "tension_scale": scale, "angle_deg": angle, "uncertainty_deg": sigma}
        )
        log(f"  level {level:.3f} tension x{scale:.2f}: {angle:.2f} +- {sigma:.2f} deg")
        return angle

    scale = 1.0
    for level in (0.25, 0.5, 0.75):
        if abs(run(level, scale) - target) <= tolerance:
            break
    while (
        len(trials) < evaluations and min(abs(t["angle_deg"] - target) for t in trials) > tolerance
    ):
        level = _solve_level([t for t in trials if t["tension_scale"] == scale], target)
        if level >= 1.0 and run(1.0, scale) < target - tolerance and entry.get("moisture", 0) > 0:
            scale *= 2.0  # friction alone cannot reach it: more cohesion
            continue
        run(level, scale)
    best = min(trials, key=lambda t: abs(t["angle_deg"] - target))
    return {
        **friction_at(best["level"]),
        "surface_tension_scale": best["tension_scale"],
        "calibration": {
            "target_angle_deg": target,
            "measured_angle_deg": round(best["angle_deg"], 2),
            "uncertainty_deg": round(best["uncertainty_deg"], 2),
            "within_tolerance": abs(best["angle_deg"] - target) <= tolerance,
            "method": "plate heap, both flanks fitted over all azimuths",
            "particles": particles,
            "trials": trials,
            "date": datetime.date.today().isoformat(),
        },
    }


def calibrate_main(argv) -> int:
    parser = argparse.ArgumentParser(
        prog="dem-twin calibrate", description=first_paragraph(__doc__)
    )
    parser.add_argument("--material", required=True)
    parser.add_argument("--angle", type=float, required=True, help="target angle [deg]")
    parser.add_argument("--library", default="config/materials.yaml")
    parser.add_argument("--tolerance", type=float, default=1.0, help="[deg]")
    parser.add_argument("--particles", type=int, default=1500)
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--work", default="calibrate_work")
    args = parser.parse_args(argv)
    path = Path(args.library)
    library = yaml.safe_load(path.read_text())
    entry = library["materials"].get(args.material)
    if entry is None:
        print(f"dem-twin calibrate: {path}: no material {args.material!r}")
        return 2
    print(f"calibrating {args.material} to {args.angle} deg")
    record = calibrate(
        entry,
        args.angle,
        args.tolerance,
        args.particles,
        Path(args.work) / args.material,
        args.device,
    )
    entry.update(record)
    path.write_text(yaml.safe_dump(library, sort_keys=False))
    print(json.dumps(record["calibration"] | {k: record[k] for k in friction_at(0)}, indent=2))
    return 0 if record["calibration"]["within_tolerance"] else 1
