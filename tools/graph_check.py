"""Compare stepping with graphs against plain launches on a shipped feeder scene.

Run from the repository root: python tools/graph_check.py [--device cuda] [--duration 0.3]
[--scene FILE] [--set solver.KEY=VALUE ...]. Two twins of the demo scene (or FILE) run the same
simulated time, one replaying captured graphs and one launching each step (with the ``--set``
launch settings, such as ``solver.step_max_registers=128``, if given); the script prints both
runs' particle counts and masses and the largest difference in position between particles of
one id. On the CPU the two are equal bit for bit (exit status 1 if not); on CUDA, where float
atomics sum in the threads' order, they agree to float32 rounding early on and drift apart as
the flow's chaos amplifies that.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

import dem_twin
from dem_twin.scene.scene import load_scene, parse_overrides

SCENE = Path(__file__).resolve().parent.parent / "config" / "scenes" / "demo_transfer.yaml"


def run(device: str, duration: float, use_graph: bool, scene=SCENE, settings=()) -> dict:
    twin = dem_twin.Twin(load_scene(scene, parse_overrides(list(settings))), device=device)
    twin.step(twin.steps_for(duration), use_graph=use_graph)
    p = twin.particles()
    order = np.argsort(p["id"])
    print(
        f"graphs={use_graph!s:5} t={twin.time:.3f} s particles={len(order)} "
        f"mass={p['mass'].sum():.4f} kg rebuilds={twin.state.rebuild_count} "
        f"faults={len(twin.faults)} {' '.join(settings)}",
        flush=True,
    )
    return {k: v[order] for k, v in p.items()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--duration", type=float, default=0.3)
    parser.add_argument("--scene", default=SCENE, help="scene file (default: the demo's)")
    parser.add_argument("--set", nargs="*", default=[], help="the plain run's KEY.PATH=VALUE")
    args = parser.parse_args()
    graphs = run(args.device, args.duration, True, args.scene)
    plain = run(args.device, args.duration, False, args.scene, args.set)
    if not np.array_equal(graphs["id"], plain["id"]):
        print("the two runs hold different particles")
        return 1
    gap = float(np.max(np.abs(graphs["position"] - plain["position"]), initial=0.0))
    same = all(np.array_equal(graphs[k], plain[k]) for k in graphs)
    print(f"largest position difference {gap:.3g} m; bit for bit equal: {same}")
    return 0 if same or args.device != "cpu" else 1


if __name__ == "__main__":
    sys.exit(main())
