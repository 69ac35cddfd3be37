"""Whether two builds run the shipped scenes bit for bit alike (a refactor's check).

    python tools/same_run.py save OUT.npz      # in each build (a git worktree of each commit)
    python tools/same_run.py compare A.npz B.npz

``save`` runs the demo transfer for 0.3 s and the 633 chute and the roll feeder for 0.15 s
each, from empty, on the CPU, and saves every particle array (sorted by id) and every sensor
channel of the run's window; ``compare`` prints the arrays that differ (exit status 1 if any).
"""

import sys
from pathlib import Path

import numpy as np

SCENES = {"demo": ("demo_transfer.yaml", 0.3), "633": ("chute_633.yaml", 0.15),
          "roll": ("roll_feeder.yaml", 0.15)}  # fmt: skip


def save(out: str) -> None:
    import dem_twin

    scenes = Path(dem_twin.__file__).resolve().parent.parent / "config" / "scenes"
    arrays = {}
    for key, (name, duration) in SCENES.items():
        twin = dem_twin.Twin(scenes / name)
        twin.run(duration)
        p = twin.particles()
        order = np.argsort(p["id"])
        arrays.update({f"{key}.{k}": v[order] for k, v in p.items()})
        if twin.scene.grid is not None:
            window = twin.sensor_window()["window"]
            arrays.update({f"{key}.w.{k}": v for k, v in window.items()})
        print(f"{key}: {len(order)} particles at t = {twin.time:.3f} s", flush=True)
    np.savez(out, **arrays)


def compare(a: str, b: str) -> int:
    x, y = np.load(a), np.load(b)
    names = sorted(set(x.files) | set(y.files))
    differ = [n for n in names if n not in x or n not in y or not np.array_equal(x[n], y[n])]
    print(f"{len(names)} arrays; differ: {differ or 'none'}")
    return 1 if differ else 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["save"] and len(sys.argv) == 3:
        save(sys.argv[2])
    elif sys.argv[1:2] == ["compare"] and len(sys.argv) == 4:
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
