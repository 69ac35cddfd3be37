"""``dem-twin repose SPEC``: build a heap, fit its angle, write JSON and a PNG."""

import argparse
import json
from pathlib import Path

from ..helptext import first_paragraph
from .heap import build_heap, load_heap_spec
from .plot import plot_heap


def repose_main(argv) -> int:
    parser = argparse.ArgumentParser(prog="dem-twin repose", description=first_paragraph(__doc__))
    parser.add_argument("spec", help="repose spec YAML (see config/repose/)")
    parser.add_argument("--out", default="repose_out", help="output folder")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--method", choices=["box", "plate"], help="override the spec")
    args = parser.parse_args(argv)
    spec = load_heap_spec(args.spec)
    if args.method:
        spec.method = args.method
    out = Path(args.out)
    result = build_heap(spec, out / "work", args.device)
    stem = Path(args.spec).stem
    png = out / f"{stem}_{spec.method}.png"
    plot_heap(result, png)
    summary = {
        "spec": str(args.spec),
        "method": spec.method,
        "angle_deg": result.fit.angle,
        "uncertainty_deg": result.fit.uncertainty,
        "left_flank_deg": result.fit.left.angle,
        "right_flank_deg": result.fit.right.angle,
        "particles_fed": spec.particles,
        "particles_in_heap_slice": int(len(result.radius)),
        "simulated_s": result.simulated_s,
        "wall_s": result.wall_s,
        "device": args.device,
        "png": str(png),
    }
    (out / f"{stem}_{spec.method}.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps(summary, indent=2))
    return 0
