"""Generate the demo chute's mesh, meshes/demo_chute.stl, from flat plates (run: python3
tools/make_meshes.py). The demo transfer is not a seed plant: a small, plausible chute for the
demo and the tests. The seed plants are plant CAD in tools/cad/ (make cad).

Every wall is an open shell of flat plates (real chutes are sheet metal and the solver needs
no inside), written in millimetres as CAD exports are; z up, x along the feed belt.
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
    along +y. Not a plant chute: a small, plausible one.

    * hood: inclined impact plate from (x 1.10, z 0.35) down to (x 0.50, z -1.55), where a
      3 m/s stream leaving the pulley strikes it about 0.5 m below the belt;
    * back plate at x = -0.35 from z -0.55 (below the pulley) to -1.55;
    * side plates at y = +-0.50 from z 0.35, the upstream one (y -0.5) to -1.55, the
      downstream one, under which the flow leaves along the belt, to -1.40; cover plate at
      z = 0.35;
    * skirts along the receiving belt at x = -0.40 and 0.55, 0.3 m high, y -0.5 to 2.5, and
      an end plate at y = -0.5.

    The hood, back plate and upstream side plate reach 50 mm below the skirts' top edge
    (z -1.5), inside them, so that no lump finds a gap between chute and skirts (with the
    plates ending 0.1 m above the skirts, lumps fell out under the back plate).
    """
    y0, y1, top, bottom, seal = -0.5, 0.5, 0.35, -1.40, -1.55
    hood_x = 0.55 + (1.10 - 0.55) * (seal - bottom) / (top - bottom)  # the hood's line at seal
    parts = [
        plate((1.10, y0, top), (1.10, y1, top), (hood_x, y1, seal), (hood_x, y0, seal)),
        plate((-0.35, y0, -0.55), (-0.35, y1, -0.55), (-0.35, y1, seal), (-0.35, y0, seal)),
        plate((-0.35, y0, top), (1.10, y0, top), (1.10, y0, seal), (-0.35, y0, seal)),
        plate((-0.35, y1, top), (1.10, y1, top), (1.10, y1, bottom), (-0.35, y1, bottom)),
        plate((-0.35, y0, top), (-0.35, y1, top), (1.10, y1, top), (1.10, y0, top)),
        plate((-0.40, -0.5, -1.8), (-0.40, 2.5, -1.8), (-0.40, 2.5, -1.5), (-0.40, -0.5, -1.5)),
        plate((0.55, -0.5, -1.8), (0.55, 2.5, -1.8), (0.55, 2.5, -1.5), (0.55, -0.5, -1.5)),
        plate((-0.40, -0.5, -1.8), (0.55, -0.5, -1.8), (0.55, -0.5, -1.5), (-0.40, -0.5, -1.5)),
    ]
    return trimesh.util.concatenate(parts)


# ------------------------------------------------------------------------------ 633-634
BUILDERS = {
    "demo_chute": demo_chute,
}


def main() -> None:
    MESHES.mkdir(exist_ok=True)
    for name, build in BUILDERS.items():
        mesh = build()
        mesh.apply_scale(1000.0)  # metres to the CAD convention, millimetres
        path = MESHES / f"{name}.stl"
        mesh.export(path)
        print(f"wrote {path} ({len(mesh.faces)} triangles)")


if __name__ == "__main__":
    main()
