"""The 1004 to 1005 transfer at the sinter plant (seed 3.3, 4.5.1): the 1004 belt throws the
raw mix against the alumina-tiled back wall of the head chute; a spoon below turns the flow
through 90 deg in plan onto the 1005 belt (run: make cad PLANTS=chute_1004).

Frame (mm, z up): the 1004 belt runs along +x, its centre-roll surface at z 0, its head pulley
on the y axis under x 0; the 1005 belt runs along +y below. The seed's figures (the design
drawing, Fig. 51-52) are missing, so every length is assumed, each with its reason in
``DIMENSIONS``. Also the generic sheet-metal helpers the 886 chute uses: polylines with rolled
bends, plates bent in the y-z plane, planar plates from outlines, trimming a plate to the
inside of its chute.
"""

import math
from collections.abc import Sequence

from build123d import Axis, Compound, Face, Shell, Solid, Wire
from common import (
    bent_plate,
    cylinder_surface,
    export,
    profile_wire,
    sheet,
    troughed_belt,
)

# ------------------------------------------------------------------------- sheet metal
OVERHANG = 20.0
"""A plate trimmed to the inside of its chute reaches this far [mm] past the plates it meets
(no slit between tessellations; the overhang lies outside, where no particle is)."""


def filleted(points: Sequence, radii: Sequence, closed: bool = False) -> list:
    """Profile segments (``common.profile_wire``) of a polyline through ``points`` (u, z) [mm]
    whose corners are rolled to ``radii`` (one per corner: the interior points, or every point
    when ``closed``; 0 keeps a sharp corner). Straight runs shorter than 1e-6 mm are left
    out, so a bend may start or end a profile."""
    pts = [tuple(map(float, p)) for p in points]
    n = len(pts)
    corners = range(n) if closed else range(1, n - 1)
    if len(radii) != len(corners):
        raise ValueError(f"{len(radii)} radii for {len(corners)} corners")
    # Each corner: (tangent point in, tangent point out, arc segment or None).
    bends = {}
    for k, radius in zip(corners, radii, strict=True):
        p, a, b = pts[k], pts[k - 1], pts[(k + 1) % n]
        u = _unit(p[0] - a[0], p[1] - a[1])
        v = _unit(b[0] - p[0], b[1] - p[1])
        cross = u[0] * v[1] - u[1] * v[0]
        turn = math.atan2(cross, u[0] * v[0] + u[1] * v[1])
        if radius <= 0.0 or abs(turn) < 1e-9:
            bends[k] = (p, p, None)
            continue
        d = radius * math.tan(0.5 * abs(turn))
        start = (p[0] - d * u[0], p[1] - d * u[1])
        end = (p[0] + d * v[0], p[1] + d * v[1])
        side = 1.0 if turn > 0 else -1.0  # the centre lies left of u on a left turn
        centre = (start[0] - side * radius * u[1], start[1] + side * radius * u[0])
        a0 = math.degrees(math.atan2(start[1] - centre[1], start[0] - centre[0]))
        bends[k] = (start, end, ("arc", centre, radius, a0, math.degrees(turn)))
    segments = []
    order = list(range(n)) + ([0] if closed else [])
    for i, j in zip(order[:-1], order[1:], strict=True):
        a = bends[i][1] if i in bends else pts[i]
        b = bends[j][0] if j in bends else pts[j]
        if math.dist(a, b) > 1e-6:
            segments.append(("line", a, b))
        if j in bends and bends[j][2] is not None:
            segments.append(bends[j][2])
    return segments


def _unit(x: float, z: float) -> tuple[float, float]:
    n = math.hypot(x, z)
    if n == 0.0:
        raise ValueError("repeated point in a profile")
    return x / n, z / n


def polyline(segments: Sequence, step: float = 10.0) -> list[tuple[float, float]]:
    """Points (u, z) [mm] along profile segments, at most ``step`` apart on arcs."""
    pts: list[tuple[float, float]] = []
    for seg in segments:
        if seg[0] == "line":
            new = [seg[1], seg[2]]
        else:
            (cx, cz), r, a0, sweep = seg[1:]
            m = max(2, int(math.ceil(abs(math.radians(sweep)) * r / step)) + 1)
            angles = [math.radians(a0 + sweep * i / (m - 1)) for i in range(m)]
            new = [(cx + r * math.cos(a), cz + r * math.sin(a)) for a in angles]
        if pts and math.dist(pts[-1], new[0]) < 1e-6:
            new = new[1:]
        pts.extend(new)
    return pts


def yz_wire(segments: Sequence, x: float = 0.0) -> Wire:
    """A profile wire whose (u, z) lie in the y-z plane (y = u) at ``x``."""
    return profile_wire(segments).rotate(Axis.Z, 90).translate((x, 0.0, 0.0))


def bent_plate_yz(segments: Sequence, x0: float, x1: float) -> Shell:
    """A plate bent along a profile (u, z) in the y-z plane (y = u), spanning x0..x1."""
    return Shell.extrude(yz_wire(segments, x0), (x1 - x0, 0.0, 0.0))


def outline_xz(segments: Sequence, y: float) -> Face:
    """A flat plate at ``y`` whose edge is the closed profile (x, z) ``segments``."""
    return Face(profile_wire(segments)).translate((0.0, y, 0.0))


def outline_yz(segments: Sequence, x: float) -> Face:
    """A flat plate at ``x`` whose edge is the closed profile (y, z) ``segments``."""
    return Face(yz_wire(segments, x))


def prism_xz(points: Sequence, y0: float, y1: float) -> Solid:
    """A prism on the polygon (x, z) ``points``, spanning y0..y1 (a chute's inside)."""
    face = sheet(*[(x, y0, z) for x, z in points])
    return Solid.extrude(face, (0.0, y1 - y0, 0.0))


def prism_yz(points: Sequence, x0: float, x1: float) -> Solid:
    """A prism on the polygon (y, z) ``points``, spanning x0..x1."""
    face = sheet(*[(x0, y, z) for y, z in points])
    return Solid.extrude(face, (x1 - x0, 0.0, 0.0))


def trim(plate, inside: Solid) -> Compound:
    """The part of ``plate`` inside the solid ``inside`` (its faces in a fixed order, so an
    export is the same file each time)."""
    faces = plate.intersect(inside)
    if not faces:
        raise ValueError("the plate lies outside its trimming solid")
    return Compound(sorted(faces, key=lambda f: tuple(round(c, 3) for c in f.center())))


def wing_height(offset: float, width: float, trough_deg: float) -> float:
    """Height [mm] of a three-roll troughed belt's surface above its centre roll at
    ``offset`` from the centre line (the centre roll a third of the width)."""
    flat = width / 6.0
    return max(abs(offset) - flat, 0.0) * math.tan(math.radians(trough_deg))


def trough_outline(
    half: float, width: float, trough_deg: float, z: float, top: float, below: float
) -> list[tuple[float, float]]:
    """Outline (u, z) [mm] of an end plate across a troughed belt between skirts at u =
    +-``half``: its lower edge ``below`` under the belt surface (centre roll at ``z``), its
    upper edge at ``top``."""
    flat = width / 6.0
    low = z + wing_height(half, width, trough_deg) - below
    return [(-half, top), (-half, low), (-flat, z - below), (flat, z - below), (half, low),
            (half, top)]  # fmt: skip


def rotated(faces, degrees: float) -> Compound:
    """Faces rotated about the z axis (a belt laid along +x turned to its direction)."""
    return Compound(list(faces)).rotate(Axis.Z, degrees)


# ------------------------------------------------------------------------------ layout
B1, TROUGH, TRANSITION, R_PULLEY = 1200.0, 35.0, 1200.0, 400.0
X_TAIL = -3000.0  # the 1004 belt modelled from here to the pulley
X_FRONT, X_BACK, Y_TAIL, Y_HEAD = -600.0, 1200.0, -800.0, 800.0
Z_COVER, Z_ENTRY, Z_FRONT_TOP, Z_BEND = 600.0, 350.0, -900.0, -1600.0
R_CORNER, R_ENTRY, R_BEND = 300.0, 50.0, 500.0
B2, Z2, X2 = 1400.0, -3200.0, 300.0  # 1005 belt: width, centre-roll surface, centre line
Y2_TAIL, Y2_HEAD = -1300.0, 4500.0
SKIRT_HALF, Z_SKIRT_TOP, Y_SKIRT_END, Y_SKIRT_HEAD = 450.0, -2600.0, -900.0, 3500.0
SEAL = 100.0  # chute plates reach this far below the skirts' top edge, inside them
SKIRT_BELOW = 12.0  # skirt boards' lower edge under the belt surface (sealed on the belt)
Z_SPOON_TOP, R_SPOON, SPOON_EXIT_DEG, Z_LIP = -1500.0, 1200.0, 25.0, -2950.0


def _cheek(x_top: float, x_skirt: float) -> tuple[float, float]:
    """The lower end (x, z) of a converging cheek plate running from (x_top, Z_BEND) through
    the skirt line (x_skirt, Z_SKIRT_TOP) to SEAL below it."""
    dx, dz = x_skirt - x_top, Z_SKIRT_TOP - Z_BEND
    z = Z_SKIRT_TOP - SEAL
    return x_top + dx * (z - Z_BEND) / dz, z


BACK_LOW = _cheek(X_BACK, X2 + SKIRT_HALF)
FRONT_LOW = _cheek(X_FRONT, X2 - SKIRT_HALF)

HOOD = filleted(
    [(X_FRONT, Z_ENTRY), (X_FRONT, Z_COVER), (X_BACK, Z_COVER), (X_BACK, Z_COVER - R_CORNER)],
    [R_ENTRY, R_CORNER],
)
BACK_WALL = filleted([(X_BACK, Z_COVER - R_CORNER), (X_BACK, Z_BEND), BACK_LOW], [R_BEND])
FRONT_WALL = filleted([(X_FRONT, Z_FRONT_TOP), (X_FRONT, Z_BEND), FRONT_LOW], [R_BEND])
SIDE_OUTLINE = filleted(
    [FRONT_LOW, (X_FRONT, Z_BEND), (X_FRONT, Z_COVER), (X_BACK, Z_COVER), (X_BACK, Z_BEND),
     BACK_LOW],
    [0.0, R_BEND, R_ENTRY, R_CORNER, R_BEND, 0.0],
    closed=True,
)  # fmt: skip


def spoon_profile() -> list:
    """The spoon in the y-z plane: from the tail side plate (y Y_TAIL) at Z_SPOON_TOP,
    tangent to it and heading straight down, rolled to R_SPOON until SPOON_EXIT_DEG below
    horizontal (+y), then straight to its lip at Z_LIP."""
    turn = math.radians(90.0 - SPOON_EXIT_DEG)
    d = R_SPOON * math.tan(0.5 * turn)
    corner = (Y_TAIL, Z_SPOON_TOP - d)
    a = math.radians(SPOON_EXIT_DEG)
    out = (corner[0] + d * math.cos(a), corner[1] - d * math.sin(a))
    lip = (out[0] + (out[1] - Z_LIP) / math.tan(a), Z_LIP)
    return filleted([(Y_TAIL, Z_SPOON_TOP), corner, lip], [R_SPOON])


def chute_inside() -> Solid:
    """The chute's inside in x-z (between the front and back walls and their cheeks, then
    between the skirts), OVERHANG wider each side, over the spoon's y range."""
    o = OVERHANG
    xs_front, xs_back = X2 - SKIRT_HALF - o, X2 + SKIRT_HALF + o
    pts = [(X_FRONT - o, Z_COVER), (X_FRONT - o, Z_BEND), (xs_front, Z_SKIRT_TOP),
           (xs_front, Z2 - 300.0), (xs_back, Z2 - 300.0), (xs_back, Z_SKIRT_TOP),
           (X_BACK + o, Z_BEND), (X_BACK + o, Z_COVER)]  # fmt: skip
    return prism_xz(pts, Y_TAIL - 100.0, Y_HEAD + 100.0)


def parts() -> dict:
    spoon_segments = spoon_profile()
    spoon_wide = bent_plate_yz(spoon_segments, X_FRONT - 100.0, X_BACK + 100.0)
    skirts = [
        sheet((x, Y_SKIRT_END, z_low), (x, Y_SKIRT_HEAD, z_low), (x, Y_SKIRT_HEAD, Z_SKIRT_TOP),
              (x, Y_SKIRT_END, Z_SKIRT_TOP))
        for x in (X2 - SKIRT_HALF, X2 + SKIRT_HALF)
        for z_low in [Z2 + wing_height(SKIRT_HALF, B2, TROUGH) - SKIRT_BELOW]
    ]  # fmt: skip
    end = trough_outline(SKIRT_HALF, B2, TROUGH, Z2, Z_SKIRT_TOP, SKIRT_BELOW)
    skirts.append(sheet(*[(X2 + u, Y_SKIRT_END, z) for u, z in end]))
    # The 1005 belt laid along +x, centred on y = -X2, then turned to run along +y.
    belt_1005 = troughed_belt(Y2_TAIL, Y2_HEAD, Z2, B2, TROUGH, 0.0, Y2_HEAD, y_centre=-X2)
    return {
        "belt_1004": troughed_belt(X_TAIL, 0.0, 0.0, B1, TROUGH, TRANSITION, 0.0),
        "head_pulley": cylinder_surface((0.0, 0.0, -R_PULLEY), (0, 1, 0), R_PULLEY, 1400.0),
        "hood": bent_plate(HOOD, Y_TAIL, Y_HEAD),
        "back_wall": bent_plate(BACK_WALL, Y_TAIL, Y_HEAD),
        "front_wall": bent_plate(FRONT_WALL, Y_TAIL, Y_HEAD),
        "side_plates": [outline_xz(SIDE_OUTLINE, y) for y in (Y_TAIL, Y_HEAD)],
        "spoon": trim(spoon_wide, chute_inside()),
        "skirts": skirts,
        "belt_1005": rotated(belt_1005, 90.0),
    }


def _spoon_numbers() -> dict:
    seg = spoon_profile()
    lip = seg[-1][2]
    arc_end = seg[-1][1]
    return {"lip_y": lip[0], "arc_end": arc_end}


S = "seed "
A = "assumed: "


def dimensions() -> list:
    n = _spoon_numbers()
    w1 = B1 / 3.0 * math.sin(math.radians(TROUGH))
    skirt_low = Z2 + wing_height(SKIRT_HALF, B2, TROUGH)
    return [
        ("transfer angle in plan, 1004 to 1005", 90, "deg",
         S + "1401: changes the direction of the interconnecting belts through 90 deg"),
        ("1004 belt direction; 1005 belt direction", "+x; +y", "-",
         A + "as the existing scene (the seed's Fig. 52 is a mirror image, figures missing)"),
        ("back wall: impact plate, alumina tiles", "x 1200, z 300 to -1600", "mm",
         S + "1649 (Fig. 57: wear in the alumina tiles at the back of the head chute) and "
         "2877 (the stream strikes the back wall); position assumed: a 2.5 m/s stream leaving "
         "the pulley top strikes it 1.05-1.15 m below the belt"),
        ("raw mix mass flow", 600, "t/h",
         S + "1646: about 100k t/week, 168 h a week"),
        ("1004 belt width", B1, "mm", A + "as the existing scene (standard 1200 mm)"),
        ("1004 and 1005 troughing angle", TROUGH, "deg",
         A + "three equal rolls at 35 deg, the common troughing for raw mix belts"),
        ("1004 belt wing edge height above the centre roll", round(w1, 1), "mm",
         "assumed: follows from the width and troughing"),
        ("1004 transition length (troughed to flat at the pulley)", TRANSITION, "mm",
         A + "about one belt width, usual for 35 deg troughs on fabric belts"),
        ("1004 belt modelled from", X_TAIL, "mm (x)", A + "the feed length the scene needs"),
        ("head pulley radius; face length", f"{R_PULLEY:g}; 1400", "mm",
         A + "as the existing scene; 100 mm clear of the side plates (no pinch)"),
        ("hood inside width (side plates at y)", f"{Y_TAIL:g} to {Y_HEAD:g}", "mm",
         A + "belt width + 2 x 200 mm, as the existing scene"),
        ("hood cover height", Z_COVER, "mm", A + "as the existing scene, clear of the stream"),
        ("hood entry plate: x; lower edge", f"{X_FRONT:g}; {Z_ENTRY:g}", "mm",
         A + f"lower edge {Z_ENTRY - w1:.0f} mm above the belt's wing edges (no pinch)"),
        ("cover-to-back-wall bend radius", R_CORNER, "mm", A + "rolled corner"),
        ("entry-plate-to-cover bend radius", R_ENTRY, "mm", A + "small press-brake bend"),
        ("front wall (under the pulley): x; top", f"{X_FRONT:g}; {Z_FRONT_TOP:g}", "mm",
         A + "200 mm clear of the pulley, below its underside (-800)"),
        ("cheek bends (walls turn to converge onto the skirts): z; radius",
         f"{Z_BEND:g}; {R_BEND:g}", "mm",
         A + "below the stream's impact (-1150) so it slides down the vertical back wall"),
        ("back cheek lower edge (x, z)", f"{BACK_LOW[0]:.0f}, {BACK_LOW[1]:.0f}", "mm",
         A + f"converges onto the back skirt, {SEAL:g} mm below its top, inside it"),
        ("front cheek lower edge (x, z)", f"{FRONT_LOW[0]:.0f}, {FRONT_LOW[1]:.0f}", "mm",
         A + f"converges onto the front skirt, {SEAL:g} mm below its top, inside it"),
        ("spoon: tangent to the tail side plate at (y, z)", f"{Y_TAIL:g}, {Z_SPOON_TOP:g}",
         "mm", A + "turns the fall to +y (the 90 deg transfer) below the cheek bends"),
        ("spoon radius", R_SPOON, "mm",
         A + "rolled liner; the seed's Graph 4 (2867-2885) argues for curved surfaces"),
        ("spoon exit angle below horizontal", SPOON_EXIT_DEG, "deg",
         A + "delivers along +y near the belt speed"),
        ("spoon arc end (y, z)", f"{n['arc_end'][0]:.0f}, {n['arc_end'][1]:.0f}", "mm",
         "assumed: follows from the radius and exit angle"),
        ("spoon lip (y, z)", f"{n['lip_y']:.0f}, {Z_LIP:g}", "mm",
         A + f"{Z_LIP - skirt_low:.0f} mm above the belt at the skirts, "
         f"{Z_LIP - Z2:.0f} mm at the centre (lumps are at most 40 mm: no pinch)"),
        ("spoon width", "between the cheeks, then the skirts", "-",
         A + f"trimmed to the chute's inside, {OVERHANG:g} mm past the plates it meets"),
        ("1005 belt width", B2, "mm", A + "as the existing scene (standard 1400 mm)"),
        ("1005 centre-roll surface height", Z2, "mm", A + "as the existing scene"),
        ("1005 centre line (x)", X2, "mm",
         A + "as the existing scene; the chute (x -600 to 1200) centred over it"),
        ("1005 belt modelled (y)", f"{Y2_TAIL:g} to {Y2_HEAD:g}", "mm",
         A + "from behind the skirts' end plate to past the outlet"),
        ("skirt boards: x", f"{X2 - SKIRT_HALF:g}, {X2 + SKIRT_HALF:g}", "mm",
         A + "900 mm apart, about two thirds of the belt width (usual practice)"),
        ("skirt boards: y; top", f"{Y_SKIRT_END:g} to {Y_SKIRT_HEAD:g}; {Z_SKIRT_TOP:g}", "mm",
         A + "from behind the chute to 2.7 m past it; 450-600 mm high above the belt"),
        ("skirt lower edge", f"{skirt_low - SKIRT_BELOW:.0f}", "mm",
         A + f"{SKIRT_BELOW:g} mm into the belt's wing (sealed; an obtuse 125 deg corner with "
         "the wing, no pinch)"),
        ("skirt end plate (tail)", f"y {Y_SKIRT_END:g}", "mm",
         A + "closes the skirts behind the spoon, its lower edge following the trough"),
    ]  # fmt: skip


def build() -> dict:
    return export("chute_1004", parts(), dimensions())


__all__ = [
    "OVERHANG",
    "bent_plate_yz",
    "build",
    "filleted",
    "outline_xz",
    "outline_yz",
    "polyline",
    "prism_xz",
    "prism_yz",
    "rotated",
    "trim",
    "trough_outline",
    "wing_height",
    "yz_wire",
]
