"""Closest-point queries for wall elements, as Warp functions.

Each query returns the closest point on the element, the feature it lies on (face, edge or
vertex) and the element's face normal, so that contacts on shared edges and vertices can be
told apart from face contacts (see ``step_walls``).
"""

import warp as wp

from .types import Walls

FEATURE_FACE = wp.constant(0)
FEATURE_EDGE = wp.constant(1)
FEATURE_VERTEX = wp.constant(2)


@wp.func
def closest_point_triangle(p: wp.vec3, a: wp.vec3, b: wp.vec3, c: wp.vec3):
    """Closest point to ``p`` on triangle abc (Ericson, Real-Time Collision Detection 5.1.5).

    Returns:
        (closest point [m], feature: FEATURE_FACE, FEATURE_EDGE or FEATURE_VERTEX).
    """
    ab = b - a
    ac = c - a
    ap = p - a
    d1 = wp.dot(ab, ap)
    d2 = wp.dot(ac, ap)
    if d1 <= 0.0 and d2 <= 0.0:
        return a, FEATURE_VERTEX
    bp = p - b
    d3 = wp.dot(ab, bp)
    d4 = wp.dot(ac, bp)
    if d3 >= 0.0 and d4 <= d3:
        return b, FEATURE_VERTEX
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        return a + ab * (d1 / (d1 - d3)), FEATURE_EDGE
    cp = p - c
    d5 = wp.dot(ab, cp)
    d6 = wp.dot(ac, cp)
    if d6 >= 0.0 and d5 <= d6:
        return c, FEATURE_VERTEX
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        return a + ac * (d2 / (d2 - d6)), FEATURE_EDGE
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), FEATURE_EDGE
    denom = 1.0 / (va + vb + vc)
    v = vb * denom
    w = vc * denom
    return a + ab * v + ac * w, FEATURE_FACE


@wp.func
def closest_point_cylinder(
    p: wp.vec3, centre: wp.vec3, axis: wp.vec3, radius: float, half_length: float, inside: int
):
    """Closest point to ``p`` on a finite cylinder.

    ``inside == 0``: a solid roll (curved face, flat end caps, rims as edges); a point inside
    the solid is pushed to the nearest surface. ``inside == 1``: the inner face of an open
    drum (no caps).

    Returns:
        (closest point [m], outward normal of the surface there (towards ``p``'s side),
        signed distance [m] (negative when ``p`` is inside the solid), feature).
    """
    rel = p - centre
    h = wp.dot(rel, axis)
    radial = rel - axis * h
    rho = wp.length(radial)
    u = wp.vec3(0.0)
    if rho > 1.0e-12:
        u = radial / rho
    else:
        # On the axis: any perpendicular direction.
        u = wp.normalize(wp.cross(axis, wp.vec3(0.3, 0.5, 0.8)))
    if inside == 1:
        q = centre + axis * h + u * radius
        return q, -u, radius - rho, FEATURE_FACE
    ah = wp.abs(h)
    s = wp.sign(h)
    if s == 0.0:
        s = 1.0
    if ah <= half_length and rho >= radius:
        return centre + axis * h + u * radius, u, rho - radius, FEATURE_FACE
    if ah > half_length and rho <= radius:
        return centre + axis * (s * half_length) + radial, axis * s, ah - half_length, FEATURE_FACE
    if ah > half_length and rho > radius:
        q = centre + axis * (s * half_length) + u * radius
        return q, wp.normalize(p - q), wp.length(p - q), FEATURE_EDGE
    # Inside the solid: leave through the nearer surface.
    if radius - rho < half_length - ah:
        return centre + axis * h + u * radius, u, rho - radius, FEATURE_FACE
    return centre + axis * (s * half_length) + radial, axis * s, ah - half_length, FEATURE_FACE


@wp.func
def wall_element(walls: Walls, code: int, x: wp.vec3):
    """Closest point, normal towards x, signed distance, feature, wall body, oriented flag.

    ``oriented`` is 1 for planes and cylinders (they know their side) and 0 for triangles
    (open shells: the side is decided from contact history).
    """
    if code < walls.triangle_count:
        p, feature = closest_point_triangle(
            x, walls.tri_a[code], walls.tri_b[code], walls.tri_c[code]
        )
        d = wp.length(x - p)
        n = walls.tri_normal[code]
        if d > 1.0e-12:
            n = (x - p) * (1.0 / d)
        return p, n, d, feature, walls.tri_wall[code], 0
    k = code - walls.triangle_count
    if k < walls.plane_count:
        n = walls.plane_normal[k]
        d = wp.dot(x - walls.plane_point[k], n)
        return x - n * d, n, d, FEATURE_FACE, walls.plane_wall[k], 1
    c = k - walls.plane_count
    p, n, d, feature = closest_point_cylinder(
        x,
        walls.cyl_centre[c],
        walls.cyl_axis[c],
        walls.cyl_radius[c],
        walls.cyl_half_length[c],
        walls.cyl_inside[c],
    )
    return p, n, d, feature, walls.cyl_wall[c], 1


@wp.func
def candidate_element(walls: Walls, code: int, x: wp.vec3):
    """``wall_element`` as a contact sees it: closest point, normal, distance, wall body and
    oriented flag, with a face of an open shell taking its own normal (towards x; which side
    the particle is on is decided from history)."""
    p, n, d, feature, wb, ori = wall_element(walls, code, x)
    if feature == FEATURE_FACE and ori == 0:
        fn = walls.tri_normal[code]
        if wp.dot(fn, n) < 0.0:
            fn = -fn
        n = fn
    return p, n, d, wb, ori
