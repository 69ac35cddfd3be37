"""``dem-twin bench worlds``: many worlds of a scene on one device, against the scene alone.

The scene runs alone, then as ``--copies`` worlds of one solver (``worlds.Worlds``), each
filled for ``--fill`` simulated seconds as fast as it can and then timed over ``--span``
simulated seconds. Reported per run: the real-time factor each world reaches (simulated
seconds per wall second), particle-steps per second over all worlds, and the worlds' gain in
throughput over the scene alone measured in the same call. Every world runs the same feed, so
each does the same work (the throughput measure); an ensemble's worlds differ.

Prints one JSON line per run; ``--profile`` adds each kernel's device time per step (CUDA).
"""

import argparse
import json

import numpy as np

from ..helptext import first_paragraph
from ..scene import find_scene
from ..scene.scene import load_scene, parse_overrides
from ..worlds import Worlds
from .bed import kernel_profile, synced
from .live import add_overrides


def run(
    scene, copies: int, device: str, fill: float, span: float, overrides: dict, profile=False
) -> dict:
    """``copies`` worlds of ``scene``: fill them, then time ``span`` simulated seconds (and,
    with ``profile``, each kernel's device time per step after it)."""
    worlds = Worlds([load_scene(scene, overrides) for _ in range(copies)], device=device)
    worlds.step(1)  # compile
    t0 = synced(worlds.solver.device)
    worlds.run(fill)
    t1 = synced(worlds.solver.device)
    sim0 = worlds.time
    worlds.run(span)
    t2 = synced(worlds.solver.device)
    active = int(np.sum(worlds.state.particles.flags.numpy() == 1))
    steps = round((worlds.time - sim0) / worlds.dt)
    dev = worlds.solver.device
    extra = {"kernel_ms_per_step": kernel_profile(worlds, 200)} if profile else {}
    return {
        "device": dev.name if dev.is_cuda else "cpu (1 thread)",
        "scene": worlds[0].scene.name,
        "overrides": overrides,
        "worlds": copies,
        "particles_active": active,
        "particles_per_world": active / copies,
        "dt_s": worlds.dt,
        "fill_s": fill,
        "fill_wall_s": t1 - t0,
        "span_s": worlds.time - sim0,
        "span_wall_s": t2 - t1,
        "real_time_factor_per_world": (worlds.time - sim0) / (t2 - t1),
        "particle_steps_per_s": active * steps / (t2 - t1),
        "ms_per_step": 1e3 * (t2 - t1) / steps,
        "split_step": worlds.solver.split_step,
        "graph": worlds.solver.uses_graphs,
        **extra,
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        prog="dem-twin bench worlds", description=first_paragraph(__doc__)
    )
    parser.add_argument("scene", help="scene file, or a shipped scene's file name")
    parser.add_argument(
        "--copies", type=int, nargs="+", default=[1, 8], help="worlds per run (1: alone)"
    )
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--fill", type=float, default=2.0, help="fast fill first [simulated s]")
    parser.add_argument("--span", type=float, default=0.5, help="timed span [simulated s]")
    parser.add_argument(
        "--profile", action="store_true", help="add each kernel's device time per step (CUDA only)"
    )
    add_overrides(parser)
    args = parser.parse_args(argv)
    scene, overrides, alone = find_scene(args.scene), parse_overrides(args.set), None
    for copies in args.copies:
        result = run(scene, copies, args.device, args.fill, args.span, overrides, args.profile)
        if copies == 1:
            alone = result
        if alone is not None:
            result["throughput_gain_over_alone"] = (
                result["particle_steps_per_s"] / alone["particle_steps_per_s"]
            )
        print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
