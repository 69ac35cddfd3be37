"""The sinter plant roll feeder and segregation plate (seed 1.5-1.6, 4.7.2, 7.3, 8.4.2; lines
620-715, 2713-2735, 3518-3530, 3722-3747), as built and with two deflector plates.

Raw mix leaves the hopper through the supply gates onto the 4 m x 1.2 m roll, which carries it
over its front and lets it fall onto the 48 deg alumina-tiled segregation plate; the mix runs
down the plate and off its foot onto the sinter strand. Section in x-z: the roll's axis is y,
its centre at the origin; its top moves towards +x (seed 668: the mix is carried on the roll
and imparted onto the plate, which lies in front of it); the plate falls in +x. Every part
spans the roll's 4 m length between two end cheeks; the scenes simulate a 0.5 m slice of it
(config/scenes/roll_feeder.yaml). All dimensions with their sources: meshes/roll_feeder/
roll_feeder.md (written by ``build``).

Parts (one STL each): ``hopper`` (back and front walls, rolled knuckles), ``supply_gates``
(eight gate leaves), ``end_cheeks``, ``segregation_plate``, ``deflector_upper`` and
``deflector_lower`` (the variant); for reference only, not walls in a scene: ``roll`` (an
analytic rotating cylinder in the scenes) and ``strand`` (the pallets; the scenes take the mix
off at the bed's surface).
"""

import math

from build123d import Face, Vector
from common import MESHES, bent_plate, cylinder_surface, export, profile_wire, sheet

# --- seed-derived -------------------------------------------------------------------------
ROLL_RADIUS = 600.0  # seed 682: 1.2 m diameter
ROLL_LENGTH = 4000.0  # seed 682: 4 m long
PLATE_DEG = 48.0  # seed 688: inclined at 48 deg
# --- assumed (see DIMENSIONS) -------------------------------------------------------------
HALF = 2010.0  # cheeks 10 mm beyond each roll end
BACK_X, BACK_Z0 = -350.0, 500.0  # hopper back wall's lower edge, 10 mm clear of the roll
GATE_X, GATE_Z0 = 250.0, 645.0  # supply gate leaves: 100 mm over the roll at x 250
KNUCKLE_Z, KNUCKLE_R, WALL_DEG = 1050.0, 200.0, 60.0  # throat to 60 deg walls
HOPPER_TOP = 2400.0
GATE_LEAVES = 8
PLATE_TOP = (300.0, -750.0)  # the plate's top edge: 208 mm below the roll
PLATE_LENGTH = 1800.0  # down the slope
BED_DROP, BED_DEPTH, PALLET_WALL = 150.0, 550.0, 600.0
STRAND_X = (-1500.0, 3500.0)
UPPER = ((700.0, -250.0), 480.0)  # deflector top edge (x, z) and length down the slope
LOWER = ((700.0, -750.0), 420.0)
TOOTH, PITCH = 1000.0 / 3.0, 1000.0  # deflector teeth: a third of the pitch wide


def _down(p, length, deg=PLATE_DEG):
    """The point ``length`` down a slope of ``deg`` (falling in +x) from p (x, z)."""
    a = math.radians(deg)
    return (p[0] + length * math.cos(a), p[1] - length * math.sin(a))


PLATE_FOOT = _down(PLATE_TOP, PLATE_LENGTH)
BED_Z = PLATE_FOOT[1] - BED_DROP
GRATE_Z = BED_Z - BED_DEPTH


def _rise(z0: float) -> float:
    """Height [mm] at which a knuckle rolled from the vertical at z0 meets the 60 deg wall."""
    return z0 + KNUCKLE_R * math.sin(math.radians(90.0 - WALL_DEG))


def back_profile() -> list:
    """Hopper back wall (x, z) [mm]: vertical throat plate from its seal gap at the roll, a
    rolled knuckle of 200 mm radius, the 60 deg hopper wall up to the top."""
    turn = 90.0 - WALL_DEG
    cx = BACK_X - KNUCKLE_R
    end = (cx + KNUCKLE_R * math.cos(math.radians(turn)), _rise(KNUCKLE_Z))
    top = (end[0] - (HOPPER_TOP - end[1]) / math.tan(math.radians(WALL_DEG)), HOPPER_TOP)
    return [
        ("line", (BACK_X, BACK_Z0), (BACK_X, KNUCKLE_Z)),
        ("arc", (cx, KNUCKLE_Z), KNUCKLE_R, 0.0, turn),
        ("line", end, top),
    ]


def front_profile() -> list:
    """Hopper front wall above the supply gates (x, z) [mm], the back wall's mirror: from the
    gates' top edge, a 200 mm knuckle, the 60 deg wall up to the top."""
    turn = 90.0 - WALL_DEG
    cx = GATE_X + KNUCKLE_R
    end = (cx - KNUCKLE_R * math.cos(math.radians(turn)), _rise(KNUCKLE_Z))
    top = (end[0] + (HOPPER_TOP - end[1]) / math.tan(math.radians(WALL_DEG)), HOPPER_TOP)
    return [
        ("arc", (cx, KNUCKLE_Z), KNUCKLE_R, 180.0, -turn),
        ("line", end, top),
    ]


def _plane_xz(x0, z0, x1, z1, y0, y1):
    """A flat plate from edge (x0, z0) to (x1, z1) in the x-z section, spanning y0..y1."""
    return sheet((x0, y0, z0), (x0, y1, z0), (x1, y1, z1), (x1, y0, z1))


def hopper():
    return [bent_plate(back_profile(), -HALF, HALF), bent_plate(front_profile(), -HALF, HALF)]


def supply_gates():
    """Gate leaves in the plane of the front wall's throat, edge to edge across the roll."""
    width = 2.0 * HALF / GATE_LEAVES
    return [
        _plane_xz(GATE_X, GATE_Z0, GATE_X, KNUCKLE_Z, -HALF + k * width, -HALF + (k + 1) * width)
        for k in range(GATE_LEAVES)
    ]


def _cheek(y: float) -> Face:
    """One end cheek at y: the hopper's end above the roll and the side of the space from the
    roll to the plate, whose front edge runs from the hopper's front top to past the plate's
    foot; its edge along the back wall follows the wall's rolled knuckle exactly."""
    back = back_profile()
    back_top = back[-1][2]
    front_top = front_profile()[-1][2]
    foot_front = (PLATE_FOOT[0] + 100.0, PLATE_FOOT[1])
    segments = [
        ("line", (BACK_X, PLATE_TOP[1]), (BACK_X, BACK_Z0)),
        *back,
        ("line", back_top, front_top),
        ("line", front_top, foot_front),
        ("line", foot_front, PLATE_FOOT),
        ("line", PLATE_FOOT, PLATE_TOP),
        ("line", PLATE_TOP, (BACK_X, PLATE_TOP[1])),
    ]
    wire = profile_wire(segments)
    return Face(wire).translate(Vector(0.0, y, 0.0))


def end_cheeks():
    return [_cheek(-HALF), _cheek(HALF)]


def segregation_plate():
    return _plane_xz(*PLATE_TOP, *PLATE_FOOT, -HALF, HALF)


def _teeth(first_centre: float):
    """Teeth centred at first_centre + k * PITCH that lie (at least partly) within the
    cheeks, clipped to them: (y0, y1) pairs."""
    out = []
    c = first_centre
    while c - PITCH > -HALF - TOOTH:
        c -= PITCH
    while c - 0.5 * TOOTH < HALF:
        y0, y1 = max(c - 0.5 * TOOTH, -HALF), min(c + 0.5 * TOOTH, HALF)
        if y1 - y0 > 1.0:
            out.append((y0, y1))
        c += PITCH
    return out


def deflector(which):
    """A comb of deflector teeth at 48 deg across the stream: the upper comb's teeth centred
    at y = -250 + k m, the lower's at +250 + k m (k integer), each a third of the pitch
    wide, so that every 0.5 m slice between the mirror planes y = +-250 + k 500 holds a
    tooth of each with a free third between (as the scenes' slice does)."""
    (top, length), centre = (UPPER, -250.0) if which == "upper" else (LOWER, 250.0)
    bottom = _down(top, length)
    return [_plane_xz(*top, *bottom, y0, y1) for y0, y1 in _teeth(centre)]


def roll():
    return cylinder_surface((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), ROLL_RADIUS, ROLL_LENGTH)


def strand():
    """The pallets' grate under the bed and their vertical sides (seed 635), 4 m inside."""
    x0, x1 = STRAND_X
    top = GRATE_Z + PALLET_WALL
    grate = sheet((x0, -HALF, GRATE_Z), (x1, -HALF, GRATE_Z), (x1, HALF, GRATE_Z),
                  (x0, HALF, GRATE_Z))  # fmt: skip
    sides = [sheet((x0, y, GRATE_Z), (x1, y, GRATE_Z), (x1, y, top), (x0, y, top))
             for y in (-HALF, HALF)]  # fmt: skip
    return [grate, *sides]


def _check() -> None:
    """Clearances the design relies on (mm)."""
    r = math.hypot(BACK_X, BACK_Z0) - ROLL_RADIUS
    assert 0.0 < r < 15.0, f"back wall seal gap {r:.1f} mm must stop the smallest parcel"
    gate_gap = GATE_Z0 - math.sqrt(ROLL_RADIUS**2 - GATE_X**2)
    assert 90.0 < gate_gap < 110.0, gate_gap
    for top, _ in (UPPER, LOWER):
        assert math.hypot(*top) - ROLL_RADIUS > 80.0, "a deflector edge is too near the roll"
    assert math.hypot(*PLATE_TOP) - ROLL_RADIUS > 150.0


def dimensions(deflectors: bool = False) -> list:
    gate_gap = GATE_Z0 - math.sqrt(ROLL_RADIUS**2 - GATE_X**2)
    seal = math.hypot(BACK_X, BACK_Z0) - ROLL_RADIUS
    foot = PLATE_FOOT
    rows = [
        ("roll diameter", 1200, "mm", "seed 682: a 4 m long cylinder with a diameter of 1.2 m"),
        ("roll length", 4000, "mm", "seed 682"),
        ("roll speed, maximum", 10, "rpm", "seed 682 (the scenes run 6 rpm, assumed)"),
        ("roll rotation", "top towards the plate (+x)", "-",
         "seed 668: the mix is accelerated to the roll's tangential velocity and imparted onto "
         "the plate in front of it"),
        ("roll axis", "y, centre at the origin", "-", "assumed: the section is x-z"),
        ("segregation plate length (across the strand)", 4020, "mm",
         "seed 688: also 4 m long (the roll's length), here reaching the cheeks"),
        ("segregation plate angle", 48, "deg", "seed 688: inclined at 48 deg to the horizontal"),
        ("segregation plate liner", "alumina tiles, flat", "-",
         "seed 688; the tiles' joints and the worn ridge (seed 670) are not modelled"),
        ("segregation plate length down the slope", PLATE_LENGTH, "mm",
         "assumed: the seed gives none; kept from the old flat-facet model"),
        ("segregation plate top edge (x, z)", PLATE_TOP, "mm",
         "assumed: 208 mm below the roll, under its front; the old model's position, where "
         "the stream lands about 1.5 m below the roll's axis (docs/reports/roll_feeder); seed "
         "703 says the flat plate stands further from the roll than the curved one proposed"),
        ("segregation plate foot (x, z)", tuple(round(v, 1) for v in foot), "mm",
         "assumed: follows from the top edge, the seed's 48 deg (688) and the length"),
        ("hopper back wall seal gap to the roll", round(seal, 1), "mm",
         "assumed: below the smallest parcel (15 mm) the scenes feed; the roll's surface moves "
         "up and out of the wedge there, so nothing is drawn into it"),
        ("hopper back wall throat (x)", BACK_X, "mm", "assumed: the old model's back plate"),
        ("supply gates", f"{GATE_LEAVES} leaves of {2 * HALF / GATE_LEAVES:.1f} mm", "mm",
         "seed 668, 680 name supply gates (plural); the leaf count is assumed"),
        ("supply gate plane (x) and lower edge (z)", (GATE_X, GATE_Z0), "mm",
         "assumed: the old model's gate"),
        ("supply gate opening over the roll", round(gate_gap, 1), "mm",
         "assumed: four parcels; it passes 130 t/h per 0.5 m at 6 rpm, above the feed, so the "
         "feed and not the gate sets the flow (seed 702: the hopper is kept 70 % full)"),
        ("hopper throat top / knuckle radius", (KNUCKLE_Z, KNUCKLE_R), "mm",
         "assumed: plates rolled from the vertical throat to the hopper walls"),
        ("hopper wall angle", WALL_DEG, "deg", "assumed: a mass-flow bin wall for damp mix"),
        ("hopper top (z)", HOPPER_TOP, "mm", "assumed: the bin above it is not modelled"),
        ("end cheeks (y)", f"+-{HALF:.0f}", "mm",
         "assumed: 10 mm beyond the roll's ends; they close the hopper's ends and the sides of "
         "the space from roll to plate"),
        ("hood or front cover", "none", "-",
         "seed 3528: photographs (Fig 167a, 168b) show the mix flowing off the roll onto the "
         "plate, an open front"),
        ("bed surface below the plate's foot", BED_DROP, "mm",
         "assumed: the plate delivers just above the bed (seed 693: to reduce the impact "
         "velocity onto the strand)"),
        ("bed depth / pallet side walls", (BED_DEPTH, PALLET_WALL), "mm",
         "assumed: a typical sinter bed; seed 635: pallets with vertical sides and a grate"),
        ("strand width inside the pallets", 2 * HALF, "mm", "assumed: the roll's length"),
    ]  # fmt: skip
    if not deflectors:
        return rows
    return rows + [
        ("deflector plates", 2, "-", "seed 3733, 3739: two deflector plates in the flow"),
        ("deflector layout", "two combs, teeth 333 mm wide at 1 m pitch, staggered by 0.5 m",
         "-",
         "assumed: the seed shows them only in its Fig 176 (missing); each plate catches a "
         "third of the stream's length and the middle third falls free, which spreads the "
         "impact (seed 3746); a 0.5 m slice holds a tooth of each"),
        ("upper deflector top edge (x, z) / length", UPPER, "mm",
         "assumed: in the stream 0.25-0.61 m below the roll's axis, its top edge 143 mm clear "
         "of the roll and 60 mm behind the stream's centre (where a run of the old model put "
         "the stream)"),
        ("lower deflector top edge (x, z) / length", LOWER, "mm",
         "assumed: in the stream 0.75-1.06 m below the roll's axis, its top edge 150 mm "
         "behind the stream"),
        ("deflector angle", PLATE_DEG, "deg", "assumed: the plate's"),
        ("deflector supports", "not modelled", "-", "assumed: kept out of the stream"),
    ]  # fmt: skip


def build() -> None:
    _check()
    parts = {
        "hopper": hopper(),
        "supply_gates": supply_gates(),
        "end_cheeks": end_cheeks(),
        "segregation_plate": segregation_plate(),
        "roll": roll(),
        "strand": strand(),
    }
    export("roll_feeder", parts, dimensions())
    parts["deflector_upper"] = deflector("upper")
    parts["deflector_lower"] = deflector("lower")
    export("roll_feeder_deflectors", parts, dimensions(True), MESHES / "roll_feeder")


if __name__ == "__main__":
    build()
