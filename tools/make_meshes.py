"""Generate the chute meshes in meshes/ from trimesh primitives (run: make meshes).

Every wall is an open shell of flat plates (two triangles each): real chutes are sheet metal,
and the solver needs no inside. Files are written in millimetres, as CAD exports are.
Dimensions and the guesses behind them are listed per mesh below.
"""

from pathlib import Path

import numpy as np
import trimesh

MESHES = Path(__file__).resolve().parent.parent / "meshes"


def plate(*corners) -> trimesh.Trimesh:
    """A flat quadrilateral plate from four corners [m], in order around its edge."""
    v = np.asarray(corners, dtype=float)
    return trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False)


def demo_chute() -> trimesh.Trimesh:
    """The demo transfer: a head chute under a 0.8 m feed belt's head pulley (radius 0.25 m,
    centre 0.25 m below the belt surface at x = 0), onto a receiving belt 1.8 m below running
    along +y. Not a plant chute (those come with the seed's scenes): a small, plausible one.

    * hood: inclined impact plate from (x 1.10, z 0.35) down to (x 0.55, z -1.40), where a
      3 m/s stream leaving the pulley strikes it about 0.5 m below the belt;
    * back plate at x = -0.35 from z -0.55 (below the pulley) to -1.40;
    * side plates at y = +-0.50 from z 0.35 to -1.40, cover plate at z = 0.35;
    * skirts along the receiving belt at x = -0.40 and 0.55, 0.3 m high, y -0.5 to 2.5, and
      an end plate at y = -0.5.
    """
    y0, y1, top, bottom = -0.5, 0.5, 0.35, -1.40
    parts = [
        plate((1.10, y0, top), (1.10, y1, top), (0.55, y1, bottom), (0.55, y0, bottom)),
        plate((-0.35, y0, -0.55), (-0.35, y1, -0.55), (-0.35, y1, bottom), (-0.35, y0, bottom)),
        plate((-0.35, y0, top), (1.10, y0, top), (1.10, y0, bottom), (-0.35, y0, bottom)),
        plate((-0.35, y1, top), (1.10, y1, top), (1.10, y1, bottom), (-0.35, y1, bottom)),
        plate((-0.35, y0, top), (-0.35, y1, top), (1.10, y1, top), (1.10, y0, top)),
        plate((-0.40, -0.5, -1.8), (-0.40, 2.5, -1.8), (-0.40, 2.5, -1.5), (-0.40, -0.5, -1.5)),
        plate((0.55, -0.5, -1.8), (0.55, 2.5, -1.8), (0.55, 2.5, -1.5), (0.55, -0.5, -1.5)),
        plate((-0.40, -0.5, -1.8), (0.55, -0.5, -1.8), (0.55, -0.5, -1.5), (-0.40, -0.5, -1.5)),
    ]
    return trimesh.util.concatenate(parts)


def main() -> None:
    MESHES.mkdir(exist_ok=True)
    for name, build in {"demo_chute": demo_chute}.items():
        mesh = build()
        mesh.apply_scale(1000.0)  # metres to the CAD convention, millimetres
        path = MESHES / f"{name}.stl"
        mesh.export(path)
        print(f"wrote {path} ({len(mesh.faces)} triangles)")


if __name__ == "__main__":
    main()
