"""Impact energy and shear work per wall of finished runs (from their wear.npz).

Usage: python tools/wall_energy.py SCENE.yaml RUN_DIR [RUN_DIR ...]
The scene gives each triangle's wall (runs written since 2026-12-16 also carry it in
wear.npz and summary.json's impact_energy_by_wall_J)."""

import sys

import numpy as np

from dem_twin import Twin


def main(argv) -> None:
    scene, runs = argv[0], argv[1:]
    walls = np.array(Twin(scene).sink_meta()["triangle_walls"])
    for run in runs:
        w = np.load(f"{run}/wear.npz")
        names = w["wall"] if "wall" in w else walls[: len(w["tri_impact_energy"])]
        parts = []
        for name in dict.fromkeys(names):
            sel = names == name
            parts.append(
                f"{name}: impact {w['tri_impact_energy'][sel].sum():.1f} J, "
                f"shear {w['tri_shear_work'][sel].sum():.1f} J"
            )
        print(f"{run}: " + "; ".join(parts))


if __name__ == "__main__":
    main(sys.argv[1:])
