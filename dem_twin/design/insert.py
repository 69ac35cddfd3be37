"""Curved chute inserts shaped around a measured stream (``stream.Centreline``), as profiles
in the stream's vertical plane (u, z) [m]; a CAD generator sweeps a profile across the chute.

``swept`` (the seed's option 1, 7.2.1.1: "the natural parabolic path ... was mapped and the
curve shaped around it"):

1. the leading edge at arc length ``lead`` on the stream's outer side, ``clearance`` beyond
   its outer edge (the 95 % point of the normal offsets);
2. an approach along which the offset from the centreline falls as a half cosine to zero,
   long enough that the insert is nowhere steeper to the stream than ``approach_deg``: it
   takes the outer layer first and meets the centreline tangentially (the meeting point);
3. a rolled turn of ``radius``, tighter than the stream's own curvature there (so the stream
   is pressed onto it and turned, not struck), to the heading ``plate_deg``;
4. a flat plate at that heading (the seed's "high angled flat plate");
5. a bottom curve of ``bottom_radius`` tangent to the plate and to the chute floor.

``simplified`` (the seed's option 2, 7.2.1.2: shapes easier to make): a flat lead-in plate
along the centreline's tangent at the same meeting point (it lies outside the stream, which
curves away below it, and is ``clearance`` clear of the outer edge where it begins), one
rolled radius to ``plate_deg`` and one flat plate onto the floor, which it meets at a kink.

Headings are degrees from +u towards +z (a falling stream's are negative); the floor is a
line through ``floor_point`` heading ``floor_deg`` (its downhill direction). ``contact``
measures how a profile meets a stream (the test of the committed insert).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from .stream import Centreline


def direction(deg: float) -> np.ndarray:
    """Unit vector (u, z) at heading ``deg``."""
    a = math.radians(deg)
    return np.array([math.cos(a), math.sin(a)])


def heading(v) -> float:
    """Heading [deg] of a vector (u, z)."""
    return math.degrees(math.atan2(v[1], v[0]))


def _right(deg: float) -> np.ndarray:
    """Unit normal on the right of heading ``deg`` (the inside of a clockwise turn)."""
    a = math.radians(deg)
    return np.array([math.sin(a), -math.cos(a)])


@dataclass
class InsertProfile:
    """An insert's profile: ``segments`` for CAD, ``points`` densely along it [m]."""

    segments: list
    """``("spline", points [k, 2], start_tangent, end_tangent)``, ``("line", a, b)`` or
    ``("arc", centre, radius, start_deg, sweep_deg)`` (angles of the radius from +u towards
    +z), end to end from the leading edge [m]."""
    points: np.ndarray
    """The profile sampled about every 10 mm [m], shape [n, 2]."""
    marks: dict = field(default_factory=dict)
    """Named points and values: leading_edge, meeting, turn_end, landing (u, z) [m];
    meeting_s [m]; approach_deg, turn_radius, plate_deg [deg, m]."""


def _arc(start, h0: float, h1: float, radius: float) -> tuple[tuple, np.ndarray]:
    """A clockwise turn (h1 < h0) of ``radius`` from ``start`` heading h0: its CAD segment
    and points."""
    if h1 >= h0:
        raise ValueError(f"a turn from {h0:.1f} to {h1:.1f} deg does not turn downwards")
    centre = np.asarray(start, float) + radius * _right(h0)
    headings = np.linspace(h0, h1, max(int(math.radians(h0 - h1) * radius / 0.01), 2) + 1)
    points = np.array([centre - radius * _right(h) for h in headings])
    return ("arc", tuple(centre), radius, h0 + 90.0, h1 - h0), points


def _line(a, b) -> tuple[tuple, np.ndarray]:
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(int(np.linalg.norm(b - a) / 0.01), 1) + 1
    return ("line", tuple(a), tuple(b)), a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


def curvature(line: Centreline, s: float) -> float:
    """Curvature [1/m] of the fitted centreline at ``s`` (positive: turning clockwise)."""
    h = np.unwrap(np.arctan2(line.tangent[:, 1], line.tangent[:, 0]))
    return float(-np.interp(s, line.s, np.gradient(h, line.s)))


def _meeting(line: Centreline, lead: float, clearance: float, approach_deg: float):
    start = line.at(lead)
    d0 = start["p95"] + clearance
    length = math.pi * d0 / (2.0 * math.tan(math.radians(approach_deg)))
    if lead + length > line.s[-1]:
        raise ValueError(
            f"the approach ({length:.2f} m from {lead:.2f} m) runs past the measured stream "
            f"({line.s[-1]:.2f} m): lead earlier or allow a steeper approach"
        )
    return d0, length


def swept(
    line: Centreline,
    *,
    lead: float,
    clearance: float,
    approach_deg: float,
    radius: float,
    plate_deg: float,
    bottom_radius: float,
    floor_point,
    floor_deg: float,
) -> InsertProfile:
    """The swept insert (option 1): see the module."""
    d0, length = _meeting(line, lead, clearance, approach_deg)
    s = np.linspace(lead, lead + length, max(int(length / 0.01), 8) + 1)
    rows = [line.at(x) for x in s]
    d = 0.5 * d0 * (1.0 + np.cos(math.pi * (s - lead) / length))
    approach = np.array([r["point"] + di * r["normal"] for r, di in zip(rows, d, strict=True)])
    meet = rows[-1]
    h_meet = heading(meet["tangent"])
    _check_turn(line, s[-1], radius)
    turn, turn_pts = _arc(approach[-1], h_meet, plate_deg, radius)
    q = turn_pts[-1]
    # The bottom curve's centre lies ``bottom_radius`` inside both the plate and the floor.
    f = np.asarray(floor_point, float)
    rhs = f - q + bottom_radius * (_right(floor_deg) - _right(plate_deg))
    a, b = np.linalg.solve(np.column_stack([direction(plate_deg), -direction(floor_deg)]), rhs)
    if a < 0.0:
        raise ValueError("the bottom curve would begin before the plate: a smaller radius")
    plate, plate_pts = _line(q, q + a * direction(plate_deg))
    bottom, bottom_pts = _arc(plate_pts[-1], plate_deg, floor_deg, bottom_radius)
    pick = max(len(approach) // 16, 1)
    knots = np.vstack([approach[:-1:pick], approach[-1:]])
    segments = [
        ("spline", knots, tuple(rows[0]["tangent"]), tuple(meet["tangent"])),
        turn,
        plate,
        bottom,
    ]
    points = np.vstack([approach, turn_pts[1:], plate_pts[1:], bottom_pts[1:]])
    marks = {
        "leading_edge": approach[0], "meeting": approach[-1], "meeting_s": float(s[-1]),
        "turn_end": q, "bottom_start": plate_pts[-1], "landing": bottom_pts[-1],
        "approach_deg": approach_deg, "turn_radius": radius, "plate_deg": plate_deg,
        "bottom_radius": bottom_radius, "lead_offset": d0, "floor_along": float(b),
    }  # fmt: skip
    return InsertProfile(segments, points, marks)


def simplified(
    line: Centreline,
    *,
    meeting_s: float,
    clearance: float,
    radius: float,
    plate_deg: float,
    floor_point,
    floor_deg: float,
) -> InsertProfile:
    """The simplified insert (option 2): a flat lead-in, one radius, one flat plate."""
    meet = line.at(meeting_s)
    t, m = meet["tangent"], meet["point"]
    # Back along the tangent until the plate is ``clearance`` clear of the outer edge.
    back = np.arange(0.0, meeting_s - line.s[0], 0.005)
    pts = m[None] - back[:, None] * t[None]
    dist, s_near = line.signed_distance(pts)
    edge = np.interp(s_near, line.s, line.p95) + clearance
    beyond = np.nonzero(dist >= edge)[0]
    if not len(beyond):
        raise ValueError("the lead-in never clears the stream: meet it further along")
    lead_pt = pts[beyond[0]]
    _check_turn(line, meeting_s, radius)
    lead_in, lead_pts = _line(lead_pt, m)
    turn, turn_pts = _arc(m, heading(t), plate_deg, radius)
    q = turn_pts[-1]
    f = np.asarray(floor_point, float)
    a, b = np.linalg.solve(np.column_stack([direction(plate_deg), -direction(floor_deg)]), f - q)
    if a <= 0.0:
        raise ValueError("the plate would not reach the floor")
    plate, plate_pts = _line(q, q + a * direction(plate_deg))
    marks = {
        "leading_edge": lead_pt, "meeting": m, "meeting_s": float(meeting_s), "turn_end": q,
        "landing": plate_pts[-1], "turn_radius": radius, "plate_deg": plate_deg,
        "kink_deg": plate_deg - floor_deg, "lead_offset": float(dist[beyond[0]]),
        "floor_along": float(b),
    }  # fmt: skip
    points = np.vstack([lead_pts, turn_pts[1:], plate_pts[1:]])
    return InsertProfile([lead_in, turn, plate], points, marks)


def _check_turn(line: Centreline, s: float, radius: float) -> None:
    kappa = curvature(line, s)
    if radius * kappa >= 1.0:
        raise ValueError(
            f"a turn of {radius} m is no tighter than the stream's own curvature there "
            f"(radius {1.0 / kappa:.2f} m): the stream would leave it"
        )


def _resample(points: np.ndarray, spacing: float) -> np.ndarray:
    """A polyline with points at most ``spacing`` [m] apart (a flat plate's section is two
    points; its angle to the stream changes along it)."""
    out = [points[:1]]
    for a, b in zip(points[:-1], points[1:], strict=True):
        n = max(int(np.ceil(np.linalg.norm(b - a) / spacing)), 1)
        out.append(a + np.linspace(0.0, 1.0, n + 1)[1:, None] * (b - a))
    return np.vstack(out)


def contact(points, line: Centreline) -> dict:
    """How a profile (points from its leading edge on, (u, z) [m]) meets a stream: where it
    first reaches the centreline (``meeting_s`` [m] along the stream, ``meeting_angle_deg``
    between the two there), the steepest angle to the stream while inside its outer edge
    before that (``band_angle_deg``), the leading edge's clearance beyond the outer edge
    (``lead_clearance`` [m]; negative: the stream strikes the edge). A profile that cut into
    the stream's core would meet the centreline at a large angle or have its leading edge
    inside the stream."""
    points = _resample(np.asarray(points, float), 0.005)
    dist, s_near = line.signed_distance(points)
    edge = np.interp(s_near, line.s, line.p95)
    inside = np.nonzero(dist <= 0.0)[0]
    if not len(inside) or inside[0] == 0:
        raise ValueError("the profile does not meet the stream from outside it")
    k = inside[0]
    tangents = np.array([line.at(x)["tangent"] for x in s_near[: k + 1]])
    seg = np.diff(points[: k + 1], axis=0)
    seg /= np.linalg.norm(seg, axis=1, keepdims=True)
    cross = np.abs(seg[:, 0] * tangents[1:, 1] - seg[:, 1] * tangents[1:, 0])
    angles = np.degrees(np.arcsin(np.clip(cross, 0.0, 1.0)))
    band = dist[1 : k + 1] <= edge[1 : k + 1]
    return {
        "meeting_s": float(s_near[k]),
        "meeting_point": points[k],
        "meeting_angle_deg": float(angles[-1]),
        "band_angle_deg": float(angles[band].max()) if band.any() else 0.0,
        "lead_clearance": float(dist[0] - edge[0]),
    }
