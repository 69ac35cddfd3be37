"""The 1401 raw material feed hopper at the GCI stockyard with its curved chute insert (seed
3.4.1-3.4.8, 4.5.2; lines 1655-1800, 2354-2359): a mobile conveyor drops coal at about
500 t/h into a square hopper with 45 deg walls over the 1401 conveyor; the insert, a 1.5 m
radius curve of 8 mm plate whose sides fit the hopper's 45 deg walls and whose foot slots
through the discharge gap leaving a 0.61 m exit, was designed from a 2D longitudinal section
and blocked almost at once in the plant, where the coal spread across the hopper onto its
side walls (seed 1778, 1785).

Axes: the 1401 belt runs along +x, its centre roll's surface at z = 0, its centre line at
y = 0; the 2D design's section is the x-z plane (seed 1717: a longitudinal cross-section).
The mobile conveyor crosses over the 1401's centre line along +y (assumed, see DIMENSIONS):
its throw lies across the design's section, where a 2D model cannot see it. Both scenes use
these meshes: config/scenes/hopper_1401.yaml (the plant) and hopper_1401_2d.yaml (the 2D
design, a slice of the same CAD along the centre line). All dimensions and their sources:
meshes/hopper_1401/hopper_1401.md (written by ``build``).

Parts: ``hopper`` (four 45 deg walls and the vertical walls above), ``curved_insert`` (the
curve, trimmed exactly to the hopper's walls, and the roof over the pocket behind it),
``skirts``, ``end_plate``, ``belt_1401`` and ``mobile_conveyor`` (troughed carry sides, belt
meshes in the scenes); for reference only: ``mobile_head_pulley`` (an analytic cylinder in
the scene).
"""

import math

from build123d import Axis, Shape, Solid, Vector, Wire
from common import (
    bent_plate,
    cylinder_surface,
    export,
    sheet,
    skirt_boards,
    troughed_belt,
)
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
from OCP.collections import List_TopoDS_Shape

# --- seed-derived -------------------------------------------------------------------------
WALL_DEG = 45.0  # seed 1732: the hopper's 45 deg internal walls
CURVE_R = 1500.0  # seed 1722: radius of curvature 1.5 m
EXIT = 610.0  # seed 1732: a 0.61 m exit hole
PLATE_T = 8.0  # seed 1755: 8 mm plate (the walls are sheets; for the record)
# --- assumed (see DIMENSIONS) -------------------------------------------------------------
Z_OUT, OUT_HALF = 550.0, 500.0  # hopper outlet: 1.0 m square, 0.55 m over the belt
TOP_HALF, Z_TOP = 1500.0, 2550.0  # 3.0 m square hopper, vertical walls above the 45 deg
Z_KNUCKLE = Z_OUT + (TOP_HALF - OUT_HALF) * math.tan(math.radians(WALL_DEG))
CURVE_END_DEG = 25.0  # the curve's foot: 25 deg below the horizontal
BELT_W, BELT_TROUGH = 1200.0, 35.0  # 1401
BELT_X = (-1000.0, 4000.0)
SKIRT_X = (-500.0, 3000.0)
MOBILE_W, MOBILE_TROUGH, MOBILE_TRANSITION = 1000.0, 35.0, 1000.0
MOBILE_INCLINE = 12.0  # deg, rising towards its head
MOBILE_LENGTH = 3000.0  # of its carry side modelled, from the pulley back
PULLEY_R, PULLEY_L = 300.0, 1100.0
PULLEY_C = (-600.0, 0.0, 3100.0)  # its top 0.85 m over the hopper's top
ROOF_DEG = 45.0  # the roof over the pocket behind the insert


def curve_profile() -> list:
    """The insert in the x-z section [mm]: vertical from the hopper's top, then the 1.5 m
    radius from the vertical to CURVE_END_DEG below the horizontal, ending on the outlet's
    plane EXIT short of the outlet's +x edge."""
    end = (OUT_HALF - EXIT, Z_OUT)
    a = math.radians(CURVE_END_DEG)
    centre = (end[0] + CURVE_R * math.sin(a), end[1] + CURVE_R * math.cos(a))
    start = (centre[0] - CURVE_R, centre[1])
    top = Z_TOP - (start[0] + TOP_HALF) * math.tan(math.radians(ROOF_DEG))
    return [
        ("line", (start[0], top), start),
        ("arc", centre, CURVE_R, 180.0, 90.0 - CURVE_END_DEG),
    ]


def _curve_centre():
    return curve_profile()[1][1]


def _interior() -> Solid:
    """The hopper's inside as a solid: the 45 deg frustum and the box above it."""

    def square(h, z):
        corners = ((-h, -h), (h, -h), (h, h), (-h, h))
        return Wire.make_polygon([Vector(x, y, z) for x, y in corners], close=True)

    frustum = Solid.make_loft([square(OUT_HALF, Z_OUT), square(TOP_HALF, Z_KNUCKLE)], ruled=True)
    box = Solid.make_loft([square(TOP_HALF, Z_KNUCKLE), square(TOP_HALF, Z_TOP)], ruled=True)
    return frustum.fuse(box)


def _common(shape: Shape, tool: Shape) -> Shape:
    """The part of shape inside tool: OCCT's boolean common run serially and left as it
    comes (build123d's ``intersect`` runs in parallel and orders its result differently
    from run to run, which would rewrite the committed STEP and STL on every build)."""
    args, tools = List_TopoDS_Shape(), List_TopoDS_Shape()
    args.Append(shape.wrapped)
    tools.Append(tool.wrapped)
    op = BRepAlgoAPI_Common()
    op.SetArguments(args)
    op.SetTools(tools)
    op.SetRunParallel(False)
    op.Build()
    if not op.IsDone():
        raise RuntimeError("boolean common failed")
    return Shape.cast(op.Shape())


def hopper():
    a, b, lo, k, top = OUT_HALF, TOP_HALF, Z_OUT, Z_KNUCKLE, Z_TOP
    walls = []
    for s in (-1.0, 1.0):
        walls += [
            sheet((s * a, -a, lo), (s * a, a, lo), (s * b, b, k), (s * b, -b, k)),
            sheet((-a, s * a, lo), (a, s * a, lo), (b, s * b, k), (-b, s * b, k)),
            sheet((s * b, -b, k), (s * b, b, k), (s * b, b, top), (s * b, -b, top)),
            sheet((-b, s * b, k), (b, s * b, k), (b, s * b, top), (-b, s * b, top)),
        ]
    return walls


def curved_insert():
    """The curve cut by the hopper's walls (its sides follow the 45 deg walls exactly, seed
    1732) and a roof over the closed pocket behind it, from the -x wall's top down to the
    insert's top: it sheds onto the curve and lies below the walls' top edge, so no coal
    lands on it and rolls out of the hopper."""
    wide = bent_plate(curve_profile(), -TOP_HALF - 200.0, TOP_HALF + 200.0)
    curve = _common(wide, _interior())
    x_back, z_back = curve_profile()[0][1]
    roof = sheet((-TOP_HALF, -TOP_HALF, Z_TOP), (x_back, -TOP_HALF, z_back),
                 (x_back, TOP_HALF, z_back), (-TOP_HALF, TOP_HALF, Z_TOP))  # fmt: skip
    return [curve, roof]


def wing_z(y: float, width: float = BELT_W, trough: float = BELT_TROUGH) -> float:
    """Height [mm] of a troughed belt's surface at |y| over its centre roll's."""
    c = width / 3.0
    return max(abs(y) - 0.5 * c, 0.0) * math.tan(math.radians(trough))


def belt_1401():
    x0, x1 = BELT_X
    return troughed_belt(x0, x1, 0.0, BELT_W, BELT_TROUGH, 0.0, x1)


def skirts():
    z = wing_z(OUT_HALF)
    return skirt_boards(*SKIRT_X, OUT_HALF, z, Z_OUT - z)


def end_plate():
    """At the loading zone's back, its lower edge on the troughed belt's section."""
    x, c, a, z = SKIRT_X[0], BELT_W / 6.0, OUT_HALF, wing_z(OUT_HALF)
    return sheet((x, -a, z), (x, -c, 0.0), (x, c, 0.0), (x, a, z), (x, a, Z_OUT), (x, -a, Z_OUT))


def mobile_tangent():
    """Where the mobile conveyor's inclined carry side meets its head pulley [mm]."""
    a = math.radians(MOBILE_INCLINE)
    cx, cy, cz = PULLEY_C
    return (cx, cy - PULLEY_R * math.sin(a), cz + PULLEY_R * math.cos(a))


def mobile_direction():
    a = math.radians(MOBILE_INCLINE)
    return (0.0, math.cos(a), math.sin(a))


def mobile_conveyor():
    """Troughed carry side running along +y and rising at MOBILE_INCLINE to the pulley, its
    wings flattening over the last MOBILE_TRANSITION: built along +x, tilted, turned."""
    faces = troughed_belt(-MOBILE_LENGTH, 0.0, 0.0, MOBILE_W, MOBILE_TROUGH, MOBILE_TRANSITION,
                          0.0)  # fmt: skip
    t = mobile_tangent()
    return [f.rotate(Axis.Y, -MOBILE_INCLINE).rotate(Axis.Z, 90.0).translate(t) for f in faces]


def mobile_head_pulley():
    return cylinder_surface(PULLEY_C, (1.0, 0.0, 0.0), PULLEY_R, PULLEY_L)


def _check() -> None:
    xc, zc = _curve_centre()
    # The curve's circle clears the -x 45 deg wall (else the insert would cut through it).
    clear = ((xc + OUT_HALF) + (zc - Z_OUT)) / math.sqrt(2.0) - CURVE_R
    assert clear > 100.0, clear
    start_x = curve_profile()[0][2][0]
    assert -TOP_HALF < start_x < -OUT_HALF and zc > Z_KNUCKLE
    d, t = mobile_direction(), mobile_tangent()
    s = (t[1] + TOP_HALF) / d[1]  # along the belt back to over the hopper's -y wall
    assert t[2] - s * d[2] - 300.0 > Z_TOP, "the mobile conveyor must pass over the hopper"


def dimensions() -> list:
    xc, zc = _curve_centre()
    top, start = curve_profile()[0][1:]
    t = mobile_tangent()
    rows = [
        ("hopper plan", "square", "-", "seed 1671: a square hopper (Fig 58)"),
        ("hopper internal wall angle", WALL_DEG, "deg", "seed 1732: the 45 deg internal walls"),
        ("hopper top", "open", "-",
         "seed 1667, 2356: coal falls from the mobile conveyor into an open hopper; no hood"),
        ("hopper outlet", 2 * OUT_HALF, "mm square",
         "assumed: the old model's; with the seed's 0.61 m exit it leaves the insert 0.39 m "
         "of it"),
        ("hopper outlet height over the 1401 centre roll", Z_OUT, "mm",
         "assumed: skirts 0.34 m high on the troughed belt's wings under the outlet"),
        ("hopper top, plan", 2 * TOP_HALF, "mm square", "assumed: the old model's"),
        ("hopper 45 deg section height", round(Z_KNUCKLE - Z_OUT, 1), "mm",
         "assumed: follows from the outlet, the top and the seed's 45 deg"),
        ("hopper vertical section height", round(Z_TOP - Z_KNUCKLE, 1), "mm",
         "assumed: the old model's"),
        ("curved insert radius", CURVE_R, "mm", "seed 1722: radius of curvature 1.5 m"),
        ("curved insert plate", PLATE_T, "mm",
         "seed 1755: the 8 mm curved chute (a sheet in the meshes)"),
        ("curved insert sides", "on the hopper's 45 deg walls", "-",
         "seed 1732: shaped to fit snugly against the 45 deg walls (trimmed by them in CAD)"),
        ("exit left by the insert's foot", EXIT, "mm",
         "seed 1732: the foot slots through the discharge gap leaving a 0.61 m exit hole"),
        ("insert foot (x, z) / angle below horizontal", ((OUT_HALF - EXIT, Z_OUT),
         CURVE_END_DEG), "mm / deg",
         "assumed: the old model's; on the outlet's plane, the turn from vertical that the "
         "1.5 m radius can make inside the hopper clearing the -x wall by 0.19 m (coal on "
         "steel, friction 0.6, cannot slide steadily down 25 deg: seed 1773's naive design)"),
        ("insert: vertical top section", (round(start[0], 1), round(start[1], 1),
         round(top[1], 1)), "mm",
         "assumed: x, then z from the arc's start up to the roof behind it"),
        ("insert arc centre (x, z)", (round(xc, 1), round(zc, 1)), "mm",
         "assumed: follows from the foot, its angle and the seed's radius"),
        ("roof over the pocket behind the insert", ROOF_DEG, "deg",
         "assumed: closes the space between insert and -x wall, from that wall's top down to "
         "the insert, and sheds onto the curve (a flat cap at the top let coal roll off it out "
         "of the hopper in a trial run)"),
        ("1401 belt width / troughing", (BELT_W, BELT_TROUGH), "mm / deg",
         "assumed: the old model's 1.2 m belt, on 3-roll 35 deg idlers (common for a loading "
         "zone; the seed gives none)"),
        ("1401 belt speed", 2.0, "m/s", "assumed: the old scene's"),
        ("skirts", f"y +-{OUT_HALF:.0f}, x {SKIRT_X[0]:.0f}..{SKIRT_X[1]:.0f}", "mm",
         "assumed: under the outlet's y edges (which they meet), sealed on the belt's wings, "
         "2.5 m beyond the hopper; seed 1661: coal escaping over the belt's sides"),
        ("end plate", f"x {SKIRT_X[0]:.0f}", "mm",
         "assumed: closes the loading zone's back under the -x wall"),
        ("mobile conveyor orientation in plan", "90 deg to 1401, along +y", "-",
         "assumed: seed 1764 puts it over the 1401's centre line, close to the insert's top; "
         "seed 1773 blames the feed's orientation and 1778, 1785 the spread across the hopper "
         "onto its side walls, which the 2D section (x-z) could not show: a throw across it"),
        ("mobile conveyor head pulley centre (x, y, z)", PULLEY_C, "mm",
         "assumed: over the 1401's centre line (seed 1764), over the insert's upper half in x, "
         "its top 0.85 m over the hopper's top"),
        ("mobile conveyor head pulley radius / face", (PULLEY_R, PULLEY_L), "mm",
         "assumed: the old scene's"),
        ("mobile conveyor width / troughing / transition", (MOBILE_W, MOBILE_TROUGH,
         MOBILE_TRANSITION), "mm / deg / mm",
         "assumed: the old scene's 1.0 m belt on 35 deg idlers, flattening over 1.0 m to the "
         "pulley"),
        ("mobile conveyor incline", MOBILE_INCLINE, "deg",
         "assumed: seed 1667, the coal is raised to the mobile conveyor's end"),
        ("mobile conveyor speed", 2.5, "m/s", "assumed: the old scene's"),
        ("mobile conveyor tangent point on the pulley", tuple(round(v, 1) for v in t), "mm",
         "assumed: follows from the pulley and the incline"),
        ("feed rate", 500, "t/h", "seed 1760: approximately 500 tonnes/hr"),
    ]  # fmt: skip
    return rows


def build() -> None:
    _check()
    parts = {
        "hopper": hopper(),
        "curved_insert": curved_insert(),
        "skirts": skirts(),
        "end_plate": end_plate(),
        "belt_1401": belt_1401(),
        "mobile_conveyor": mobile_conveyor(),
        "mobile_head_pulley": mobile_head_pulley(),
    }
    export("hopper_1401", parts, dimensions())


if __name__ == "__main__":
    build()
