"""``dem-twin bench soak SCENE``: a long run with memory sampled (a plant twin runs for weeks).

Steps the scene ``--steps`` times, taking a frame (the outputs a live window hands out) every
``--every`` steps, and samples the process's resident memory then. Reports memory at each
sample, its growth after the first sample (start-up and kernel loading are over by then), the
faults (non-finite particles) and the particles at the end. Prints JSON lines, the last one
the summary.
"""

import argparse
import json
import math
import resource
import time
from pathlib import Path

from ..helptext import first_paragraph
from ..scene import find_scene
from ..twin import Twin


def resident_mib() -> float:
    """Resident set size of this process now [MiB] (Linux /proc; peak RSS elsewhere)."""
    try:
        pages = int(Path("/proc/self/statm").read_text().split()[1])
        return pages * resource.getpagesize() / 2**20
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run(scene, device: str, steps: int, every: int) -> dict:
    twin = Twin(scene, device=device)
    samples = []
    start = time.perf_counter()
    done = 0
    while done < steps:
        count = min(every, steps - done)
        twin.step(count)
        done += count
        frame = twin.frame()
        d = frame["diagnostics"]
        sample = {
            "steps": done,
            "simulated_s": twin.time,
            "wall_s": time.perf_counter() - start,
            "resident_MiB": resident_mib(),
            "particles": d["particle_count"],
            "faults": len(twin.faults),
            "kinetic_energy_J": d["kinetic_energy"],
        }
        samples.append(sample)
        print(json.dumps(sample), flush=True)
    first, last = samples[0], samples[-1]
    return {
        "scene": twin.scene.name,
        "device": device,
        "steps": done,
        "simulated_s": twin.time,
        "wall_s": last["wall_s"],
        "resident_MiB_first": first["resident_MiB"],
        "resident_MiB_last": last["resident_MiB"],
        "resident_MiB_max": max(s["resident_MiB"] for s in samples),
        "growth_MiB_after_first": last["resident_MiB"] - first["resident_MiB"],
        "faults": last["faults"],
        "finite": all(math.isfinite(s["kinetic_energy_J"]) for s in samples),
        "particles_end": last["particles"],
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        prog="dem-twin bench soak", description=first_paragraph(__doc__)
    )
    parser.add_argument("scene", help="scene file, or a shipped scene's file name")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--every", type=int, default=50_000, help="steps between samples")
    args = parser.parse_args(argv)
    scene = find_scene(args.scene)
    print(json.dumps({"summary": run(scene, args.device, args.steps, args.every)}), flush=True)


if __name__ == "__main__":
    main()
