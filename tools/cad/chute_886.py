"""The 886 head chute on the sinter plant's blended ore line (seed 8.4.3, lines 3696-3721): a
rock box shelf on the impact wall retains wet fines (6 wt %, Table 7) so that the stream
strikes retained material; the overflow drops onto a rolled bottom section (spoon) that
delivers backwards, along -x, onto the receiving belt between skirts (run: make cad
PLANTS=chute_886).

Frame (mm, z up): the 886 belt runs along +x, its centre-roll surface at z 0, its head pulley
on the y axis under x 0; the receiving belt runs along -x below, as in the existing scene. The
seed's Fig. 171 (the design) is missing: every length is assumed or sized from the seed's
material (the retained bed's 38 deg angle of repose), each with its reason in
``dimensions()``. Sheet-metal helpers from chute_1004.
"""

import math

from chute_1004 import (
    OVERHANG,
    bent_plate_yz,
    filleted,
    outline_xz,
    outline_yz,
    prism_yz,
    rotated,
    trim,
    trough_outline,
    wing_height,
)
from common import bent_plate, cylinder_surface, export, sheet, troughed_belt

B1, TROUGH, TRANSITION, R_PULLEY, PULLEY_FACE = 1200.0, 35.0, 1200.0, 400.0, 1200.0
X_TAIL = -3000.0
X_BACK, X_FRONT, Y_HALF = -700.0, 1400.0, 700.0
Z_COVER, Z_ENTRY, Z_BACK_TOP = 600.0, 350.0, -900.0
R_CORNER, R_ENTRY = 300.0, 50.0
# Rock box: a shelf on the impact wall with a lip at its free edge.
Z_SHELF, X_LIP, LIP = -1900.0, 900.0, 150.0
REPOSE_DEG = 38.0  # seed 3415 (Table 7, fines ore 886 HC)
V_BELT = 2.5  # m/s, the scene's belt speed (sizes the rock box against the stream)
# Side plates: vertical, then a rolled bend into cheeks converging onto the skirts.
Z_SIDE_BEND, R_SIDE_BEND = -2400.0, 500.0
# Receiving belt (runs along -x), skirts.
B2, Z2 = 1400.0, -3900.0
X2_TAIL, X2_HEAD = 1800.0, -3600.0
SKIRT_HALF, Z_SKIRT_TOP, X_SKIRT_END, X_SKIRT_HEAD = 450.0, -3300.0, 1500.0, -3000.0
SEAL, SKIRT_BELOW = 100.0, 12.0
# Spoon (bottom section): from the impact wall below the shelf, 70 deg rolled to 25 deg.
Z_SPOON_TOP, SPOON_TOP_DEG, SPOON_EXIT_DEG, R_SPOON = -2000.0, 70.0, 25.0, 2000.0
LIP_SPOON = (-200.0, -3600.0)


def _cheek_low() -> tuple[float, float]:
    """Lower end (y, z) of the +y cheek: from (Y_HALF, Z_SIDE_BEND) through the skirt line
    (SKIRT_HALF, Z_SKIRT_TOP) to SEAL below it."""
    dy, dz = SKIRT_HALF - Y_HALF, Z_SKIRT_TOP - Z_SIDE_BEND
    z = Z_SKIRT_TOP - SEAL
    return Y_HALF + dy * (z - Z_SIDE_BEND) / dz, z


CHEEK_LOW = _cheek_low()
Z_SIDE_SPLIT = Z_SIDE_BEND + 200.0
"""The flat side plates end and the bent cheek strips begin here (above the bend)."""

HOOD = filleted(
    [(X_BACK, Z_ENTRY), (X_BACK, Z_COVER), (X_FRONT, Z_COVER), (X_FRONT, Z_COVER - R_CORNER)],
    [R_ENTRY, R_CORNER],
)
SIDE_UPPER = filleted(
    [(X_BACK, Z_SIDE_SPLIT), (X_BACK, Z_COVER), (X_FRONT, Z_COVER), (X_FRONT, Z_SIDE_SPLIT)],
    [0.0, R_ENTRY, R_CORNER, 0.0],
    closed=True,
)
CHEEK = filleted([(Y_HALF, Z_SIDE_SPLIT), (Y_HALF, Z_SIDE_BEND), CHEEK_LOW], [R_SIDE_BEND])
"""The +y cheek strip's profile (y, z); the -y one is its mirror."""
ROCK_BOX = filleted([(X_FRONT, Z_SHELF), (X_LIP, Z_SHELF), (X_LIP, Z_SHELF + LIP)], [0.0])


def end_outline(z_top: float) -> list:
    """Closed outline (y, z) of a plate across the chute (front or back wall) from z_top down
    to the cheeks' lower edge, its sides following the side plates and cheeks."""
    low = CHEEK_LOW
    return filleted(
        [(-low[0], low[1]), (-Y_HALF, Z_SIDE_BEND), (-Y_HALF, z_top), (Y_HALF, z_top),
         (Y_HALF, Z_SIDE_BEND), low],
        [0.0, R_SIDE_BEND, 0.0, 0.0, R_SIDE_BEND, 0.0],
        closed=True,
    )  # fmt: skip


def spoon_profile() -> list:
    """The spoon (x, z): SPOON_TOP_DEG below horizontal from the impact wall at Z_SPOON_TOP,
    rolled to R_SPOON, SPOON_EXIT_DEG at its lip, heading -x."""
    a, b = math.radians(SPOON_TOP_DEG), math.radians(SPOON_EXIT_DEG)
    u = (-math.cos(a), -math.sin(a))  # from the wall, down and back
    v = (-math.cos(b), -math.sin(b))  # towards the lip
    p, q = (X_FRONT, Z_SPOON_TOP), LIP_SPOON
    # p + s u = q - t v: the corner where the two straight runs meet.
    det = u[0] * v[1] - u[1] * v[0]
    s = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / det
    corner = (p[0] + s * u[0], p[1] + s * u[1])
    return filleted([p, corner, q], [R_SPOON])


def spoon_inside():
    """The chute's inside across y (between the side plates, their cheeks, then the skirts),
    OVERHANG wider each side, over the spoon's x range."""
    o = OVERHANG
    pts = [
        (-Y_HALF - o, Z_SHELF),
        (-Y_HALF - o, Z_SIDE_BEND),
        (-SKIRT_HALF - o, Z_SKIRT_TOP),
        (-SKIRT_HALF - o, Z2 - 300.0),
        (SKIRT_HALF + o, Z2 - 300.0),
        (SKIRT_HALF + o, Z_SKIRT_TOP),
        (Y_HALF + o, Z_SIDE_BEND),
        (Y_HALF + o, Z_SHELF),
    ]
    return prism_yz(pts, X_BACK - 1000.0, X_FRONT + 100.0)


def _mirror_y(segments: list) -> list:
    out = []
    for seg in segments:
        if seg[0] == "line":
            out.append(("line", (-seg[1][0], seg[1][1]), (-seg[2][0], seg[2][1])))
        else:
            (cy, cz), r, a0, sweep = seg[1:]
            out.append(("arc", (-cy, cz), r, 180.0 - a0, -sweep))
    return out


def parts() -> dict:
    spoon_wide = bent_plate(spoon_profile(), -Y_HALF - 100.0, Y_HALF + 100.0)
    z_low = Z2 + wing_height(SKIRT_HALF, B2, TROUGH) - SKIRT_BELOW
    skirts = [
        sheet((X_SKIRT_HEAD, y, z_low), (X_SKIRT_END, y, z_low), (X_SKIRT_END, y, Z_SKIRT_TOP),
              (X_SKIRT_HEAD, y, Z_SKIRT_TOP))
        for y in (-SKIRT_HALF, SKIRT_HALF)
    ]  # fmt: skip
    end = trough_outline(SKIRT_HALF, B2, TROUGH, Z2, Z_SKIRT_TOP, SKIRT_BELOW)
    skirts.append(sheet(*[(X_SKIRT_END, u, z) for u, z in end]))
    # The receiving belt laid along +x from -X2_TAIL to -X2_HEAD, then turned to run -x.
    receiving = troughed_belt(-X2_TAIL, -X2_HEAD, Z2, B2, TROUGH, 0.0, -X2_HEAD)
    return {
        "belt_886": troughed_belt(X_TAIL, 0.0, 0.0, B1, TROUGH, TRANSITION, 0.0),
        "head_pulley": cylinder_surface((0.0, 0.0, -R_PULLEY), (0, 1, 0), R_PULLEY, PULLEY_FACE),
        "hood": bent_plate(HOOD, -Y_HALF, Y_HALF),
        "impact_wall": outline_yz(end_outline(Z_COVER - R_CORNER), X_FRONT),
        "rock_box": bent_plate(ROCK_BOX, -Y_HALF, Y_HALF),
        "back_plate": outline_yz(end_outline(Z_BACK_TOP), X_BACK),
        "side_plates": [
            outline_xz(SIDE_UPPER, -Y_HALF),
            outline_xz(SIDE_UPPER, Y_HALF),
            bent_plate_yz(CHEEK, X_BACK, X_FRONT),
            bent_plate_yz(_mirror_y(CHEEK), X_BACK, X_FRONT),
        ],
        "spoon": trim(spoon_wide, spoon_inside()),
        "skirts": skirts,
        "receiving_belt": rotated(receiving, 180.0),
    }


def _stream_on_bed() -> tuple[float, float]:
    """Where the lower edge of a stream leaving the pulley top horizontally at V_BELT meets
    the rock box's retained bed (lip top rising at REPOSE_DEG to the wall) [mm]."""
    k = 9.81 / (2.0 * V_BELT**2) * 1e-3  # z = -k x^2 [mm]
    t = math.tan(math.radians(REPOSE_DEG))
    z_lip = Z_SHELF + LIP
    # -k x^2 = z_lip + t (x - X_LIP)
    a, b, c = k, t, z_lip - t * X_LIP
    x = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return x, -k * x * x


S = "seed "
A = "assumed: "


def dimensions() -> list:
    bed_wall = Z_SHELF + LIP + (X_FRONT - X_LIP) * math.tan(math.radians(REPOSE_DEG))
    hit = _stream_on_bed()
    k = 9.81 / (2.0 * V_BELT**2) * 1e-3
    wall_hit = -k * X_FRONT**2
    seg = spoon_profile()
    arc = next(s for s in seg if s[0] == "arc")
    skirt_low = Z2 + wing_height(SKIRT_HALF, B2, TROUGH)
    w1 = B1 / 3.0 * math.sin(math.radians(TROUGH))
    return [
        ("rock box shelf on the impact wall", "yes", "-",
         S + "3698 (the head chute uses a rock box shelf to minimise internal wear), "
         "3701 (Fig. 171)"),
        ("retained bed angle (sizes the rock box)", REPOSE_DEG, "deg",
         S + "3415 (Table 7: fines ore 886 HC, angle of repose 38 deg, 6 wt % at 3416)"),
        ("rock box shelf: z; from the wall to the lip (depth)",
         f"{Z_SHELF:g}; {X_FRONT - X_LIP:g}", "mm",
         A + f"the bed from the lip at {REPOSE_DEG:g} deg reaches the wall at {bed_wall:.0f}, "
         f"above where the stream would strike the bare wall ({wall_hit:.0f}): the stream "
         f"lands on retained material at ({hit[0]:.0f}, {hit[1]:.0f}); seed 3708: the "
         "build-up protects the boundary"),
        ("rock box lip height", LIP, "mm", A + "a box of retained fines 150 mm deep at the lip"),
        ("886 belt direction; receiving belt direction", "+x; -x", "-",
         A + "as the existing scene (a reversing transfer; the seed's Fig. 171 is missing)"),
        ("886 belt speed", V_BELT, "m/s", A + "as the existing scene"),
        ("886 belt width; troughing", f"{B1:g}; {TROUGH:g}", "mm; deg",
         A + "1200 mm as the existing scene; three equal rolls at 35 deg, common for ore belts"),
        ("886 transition length (troughed to flat at the pulley)", TRANSITION, "mm",
         A + "about one belt width, usual for 35 deg troughs on fabric belts"),
        ("886 belt modelled from", X_TAIL, "mm (x)", A + "the feed length the scene needs"),
        ("head pulley radius; face length", f"{R_PULLEY:g}; {PULLEY_FACE:g}", "mm",
         A + "as the existing scene; its ends 100 mm clear of the side plates (no pinch)"),
        ("hood inside: x; y", f"{X_BACK:g} to {X_FRONT:g}; +-{Y_HALF:g}", "mm",
         A + "as the existing scene"),
        ("hood cover height; cover-to-impact-wall bend radius",
         f"{Z_COVER:g}; {R_CORNER:g}", "mm", A + "clear of the stream; rolled corner"),
        ("hood entry plate lower edge", Z_ENTRY, "mm",
         A + f"{Z_ENTRY - w1:.0f} mm above the belt's wing edges (no pinch)"),
        ("impact wall (x)", f"{X_FRONT:g}, z {Z_COVER - R_CORNER:g} to {CHEEK_LOW[1]:g}", "mm",
         A + "above the rock box it takes the stream's top layer; below the spoon it closes "
         "the chute down inside the skirts"),
        ("back plate under the pulley: x; top", f"{X_BACK:g}; {Z_BACK_TOP:g}", "mm",
         A + "300 mm clear of the pulley, below its underside (-800), as the existing scene"),
        ("side plates: vertical to; bend radius", f"{Z_SIDE_BEND:g}; {R_SIDE_BEND:g}", "mm",
         A + "below the rock box, then converging onto the skirts"),
        ("cheek lower edge (y, z)", f"+-{CHEEK_LOW[0]:.0f}, {CHEEK_LOW[1]:.0f}", "mm",
         A + f"{SEAL:g} mm below the skirts' top edge, inside them"),
        ("spoon: starts on the impact wall at z; angle", f"{Z_SPOON_TOP:g}; {SPOON_TOP_DEG:g}",
         "mm; deg", A + "under the shelf, catching the rock box's overflow"),
        ("spoon radius", R_SPOON, "mm",
         A + "rolled bottom section (the seed, 3698, cites curved chutes as the alternative)"),
        ("spoon arc (from, to)",
         f"({arc[1][0] + arc[2] * math.cos(math.radians(arc[3])):.0f}, "
         f"{arc[1][1] + arc[2] * math.sin(math.radians(arc[3])):.0f}) to "
         f"({seg[-1][1][0]:.0f}, {seg[-1][1][1]:.0f})", "mm",
         "assumed: follows from the angles, the radius and the lip"),
        ("spoon exit angle; lip (x, z)",
         f"{SPOON_EXIT_DEG:g}; {LIP_SPOON[0]:g}, {LIP_SPOON[1]:g}", "deg; mm",
         A + f"delivers along -x near the belt speed; {LIP_SPOON[1] - skirt_low:.0f} mm "
         f"above the belt at the skirts, {LIP_SPOON[1] - Z2:.0f} at the centre (lumps are at "
         "most 50 mm: no pinch)"),
        ("spoon width", "between the side plates, cheeks, then skirts", "-",
         A + f"trimmed to the chute's inside, {OVERHANG:g} mm past the plates it meets"),
        ("receiving belt width; troughing", f"{B2:g}; {TROUGH:g}", "mm; deg",
         A + "1400 mm as the existing scene; 35 deg three-roll"),
        ("receiving belt centre-roll surface", Z2, "mm", A + "as the existing scene"),
        ("receiving belt modelled (x)", f"{X2_TAIL:g} to {X2_HEAD:g}", "mm",
         A + "from behind the skirts' end plate to past the outlet"),
        ("skirt boards: y; top", f"+-{SKIRT_HALF:g}; {Z_SKIRT_TOP:g}", "mm",
         A + "900 mm apart, about two thirds of the belt width; 450-600 mm high"),
        ("skirt boards: x", f"{X_SKIRT_END:g} to {X_SKIRT_HEAD:g}", "mm",
         A + "from behind the impact wall to 2.3 m past the back plate, as the existing scene"),
        ("skirt lower edge", f"{skirt_low - SKIRT_BELOW:.0f}", "mm",
         A + f"{SKIRT_BELOW:g} mm into the belt's wing (sealed; an obtuse corner, no pinch)"),
        ("skirt end plate (tail)", f"x {X_SKIRT_END:g}", "mm",
         A + "closes the skirts behind the chute, its lower edge following the trough"),
    ]  # fmt: skip


def build() -> dict:
    return export("chute_886", parts(), dimensions())
