"""Sheet-metal parts for the chute meshes (tools/make_meshes.py): flat plates, plates bent
along a profile, convex side plates, circular arcs. Every part is an open shell (two-sided
walls need no inside); coordinates in metres, z up."""

import numpy as np
import trimesh


def plate(*corners) -> trimesh.Trimesh:
    """A flat quadrilateral plate from four corners [m], in order around its edge."""
    v = np.asarray(corners, dtype=float)
    return trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False)


def polygon(points) -> trimesh.Trimesh:
    """A flat convex polygon (fan of triangles) from its corners in order [m]."""
    v = np.asarray(points, dtype=float)
    faces = [[0, k, k + 1] for k in range(1, len(v) - 1)]
    return trimesh.Trimesh(v, faces, process=False)


def extrude(profile_xz, y0: float, y1: float) -> trimesh.Trimesh:
    """A plate bent along a polyline in the x-z plane, spanning y0..y1: one flat facet per
    segment of the profile."""
    pts = np.asarray(profile_xz, dtype=float)
    parts = [
        plate((a[0], y0, a[1]), (a[0], y1, a[1]), (b[0], y1, b[1]), (b[0], y0, b[1]))
        for a, b in zip(pts[:-1], pts[1:], strict=True)
    ]
    return trimesh.util.concatenate(parts)


def side(points_xz, y: float) -> trimesh.Trimesh:
    """A side plate at ``y`` whose outline is a convex polygon in the x-z plane."""
    return polygon([(x, y, z) for x, z in points_xz])


def heading(deg: float) -> np.ndarray:
    """Unit direction in the x-z plane at ``deg`` from +x (negative: downwards)."""
    a = np.radians(deg)
    return np.array([np.cos(a), np.sin(a)])


def left(deg: float) -> np.ndarray:
    """Unit normal 90 deg anticlockwise (seen with x right, z up) of heading ``deg``."""
    a = np.radians(deg)
    return np.array([-np.sin(a), np.cos(a)])


def arc(start, start_deg: float, end_deg: float, radius: float, facet: float = 0.08):
    """Points of a wall that turns a flow from heading ``start_deg`` to ``end_deg`` on a
    circle of ``radius`` [m], beginning at ``start`` (x, z) [m]; the wall is on the outside of
    the turn; facets about ``facet`` long."""
    sign = 1.0 if end_deg < start_deg else -1.0  # clockwise: the wall is on the left
    centre = np.asarray(start, float) - sign * radius * left(start_deg)
    sweep = abs(np.radians(start_deg - end_deg)) * radius
    angles = np.linspace(start_deg, end_deg, max(int(np.ceil(sweep / facet)), 1) + 1)
    return np.array([centre + sign * radius * left(a) for a in angles])


def tangent_arc_to_line(start, start_deg, radius, line_point, line_deg, facet=0.08):
    """A straight run from ``start`` along ``start_deg`` and then an arc of ``radius`` turning
    onto the line through ``line_point`` heading ``line_deg``, which the arc meets
    tangentially (the wall on the outside of the turn). Returns the points from ``start`` to
    the tangent point."""
    start, line_point = np.asarray(start, float), np.asarray(line_point, float)
    sign = 1.0 if line_deg < start_deg else -1.0
    d0, n0 = heading(start_deg), sign * left(start_deg)
    d1, n1 = heading(line_deg), sign * left(line_deg)
    # The arc's centre lies ``radius`` inside both lines:
    # start - r n0 + s d0 = line_point - r n1 + u d1; solve for s and u.
    s, _ = np.linalg.solve(
        np.stack([d0, -d1], axis=1), line_point - radius * n1 - start + radius * n0
    )
    if s < 0:
        raise ValueError("the arc would start before the straight run")
    corner = start + s * d0
    return np.vstack([start[None], arc(corner, start_deg, line_deg, radius, facet)])


def parabola(origin, speed: float, x0: float, x1: float, offset: float, facet: float = 0.08):
    """A wall following the free-flight path of a stream leaving ``origin`` (x, z)
    horizontally at ``speed`` [m/s], ``offset`` [m] outside it (above), from x0 to x1."""
    g = 9.81
    xs = np.linspace(x0, x1, max(int(np.ceil((x1 - x0) / facet * 1.5)), 2) + 1)
    pts = []
    for x in xs:
        dx = x - origin[0]
        z = origin[1] - g * dx**2 / (2 * speed**2)
        slope = -g * dx / speed**2
        normal = np.array([-slope, 1.0]) / np.hypot(slope, 1.0)
        pts.append(np.array([x, z]) + offset * normal)
    return np.array(pts)


def slope_deg(points) -> float:
    """Heading of the last segment of a polyline [deg]."""
    d = np.asarray(points[-1]) - np.asarray(points[-2])
    return float(np.degrees(np.arctan2(d[1], d[0])))
