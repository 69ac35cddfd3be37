"""Generate the chute meshes in meshes/ from trimesh primitives (run: make meshes).

Every wall is an open shell of flat plates (real chutes are sheet metal and the solver needs
no inside), written in millimetres as CAD exports are. The seed (Bridgeman 2010) names the
plant chutes but gives few dimensions: each function says which figures come from the seed
and lists every guess. All scenes use z up; x is the direction of the feed belt's travel
unless stated.
"""

from pathlib import Path

import numpy as np
import trimesh
from mesh_parts import (
    arc,
    heading,
    parabola,
    plate,
    slope_deg,
    tangent_arc_to_line,
)

MESHES = Path(__file__).resolve().parent.parent / "meshes"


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
# The 633-634 head chute and its curved inserts are plant CAD now: tools/cad/chute_633.py
# (make cad PLANTS=chute_633) writes meshes/chute_633/ with every dimension, seed-derived or
# assumed. What stays here is the earlier facet model's insert profile, which
# tests/scene/test_shipped.py still checks; it builds no mesh. Its guesses: the deflector
# plate from (x 1.82, z 0.7) to (1.0, -1.4), the front plate to (0.55, -2.4), the floor at
# 55 deg to (-0.45, -3.83), the 633 belt at 2.6 m/s over a pulley of radius 0.4 m.
DEFLECTOR = ((1.82, 0.7), (1.0, -1.4))
FRONT = ((1.0, -1.4), (0.55, -2.4))
FLOOR = ((0.55, -2.4), (-0.45, -3.83))
BELT_633_SPEED = 2.6


def _check_inside(profile, label: str, clearance: float = 0.03) -> None:
    """Refuse an insert profile that would cut through the deflector or front plate."""
    for a, b in (DEFLECTOR, FRONT):
        a, b = np.asarray(a), np.asarray(b)
        d = (b - a) / np.linalg.norm(b - a)
        normal = np.array([d[1], -d[0]])  # towards the inside of the chute (-x side)
        for p in profile:
            t = np.dot(p - a, d)
            if 0.0 <= t <= np.linalg.norm(b - a) and np.dot(p - a, normal) < clearance:
                raise ValueError(f"{label}: point {p} is not inside the chute")


def insert_633(option: int) -> np.ndarray:
    """Profile (x, z) of the curved insert of option 1 or 2, from where it meets the stream to
    where it lands tangentially on the chute floor.

    Option 1 (seed 7.2.1.1): a top section that follows the stream's free-flight parabola
    0.12 m outside it (the seed "superimposed the flow trajectory") from x 0.40 to 0.70 and
    then tightens on a 0.7 m radius to 110 deg below horizontal (turning the stream before it
    reaches the deflector), a high-angled flat plate at that angle inside the front plate, and
    a 1.0 m radius bottom curve onto the 55 deg floor. Guesses: the 0.12 m offset (the
    stream's thickness), the radii and the 110 deg plate.
    Option 2 (seed 7.2.1.2: "remove complexities ... easier and more cost effective"): a
    straight lead-in plate at 36 deg (tangent to the stream near x 0.5), one rolled plate of
    0.8 m radius to 110 deg, and one flat plate that lands 0.3 m down the floor at a kink
    instead of a bottom curve. Guesses: all of those numbers.
    """
    floor_deg = slope_deg(FLOOR)
    floor0, floor_dir = np.asarray(FLOOR[0]), heading(floor_deg)
    if option == 1:
        top = parabola((0.0, 0.0), BELT_633_SPEED, 0.40, 0.70, 0.12)
        bend = arc(top[-1], slope_deg(top), -110.0, 0.7)
        drop = tangent_arc_to_line(bend[-1], -110.0, 1.0, floor0, floor_deg)
        profile = np.vstack([top, bend[1:], drop[1:]])
    elif option == 2:
        lead = np.array([(0.45, 0.0), (0.45, 0.0) + 0.35 * heading(-36.0)])
        bend = arc(lead[-1], -36.0, -110.0, 0.8)
        # One flat plate from the rolled plate's end to 0.3 m down the floor.
        profile = np.vstack([lead, bend[1:], (floor0 + 0.3 * floor_dir)[None]])
    else:
        raise ValueError("option is 1 or 2")
    _check_inside(profile, f"633 option {option}")
    return profile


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
