"""Kernels that insert, remove and reset particles between steps."""

import warp as wp

from .anomalies import LOST, SUM_LOST_FACE, SUM_LOST_WALL, Anomalies, record_anomaly
from .types import PARTICLE_ACTIVE, Contacts, Particles


@wp.kernel(enable_backward=False)
def scatter_particles(
    slots: wp.array(dtype=int),
    x_new: wp.array(dtype=wp.vec3),
    v_new: wp.array(dtype=wp.vec3),
    w_new: wp.array(dtype=wp.vec3),
    radius_new: wp.array(dtype=float),
    material_new: wp.array(dtype=int),
    id_new: wp.array(dtype=int),
    liquid_new: wp.array(dtype=float),
    density: wp.array(dtype=float),
    x: wp.array(dtype=wp.vec3),
    v: wp.array(dtype=wp.vec3),
    w: wp.array(dtype=wp.vec3),
    particles: Particles,
    bridges: wp.array(dtype=int),
    contacts: Contacts,
):
    """Write new particles into ``slots``, with empty lists and no wall history."""
    k = wp.tid()
    i = slots[k]
    r = radius_new[k]
    m = (4.0 / 3.0) * wp.pi * r * r * r * density[material_new[k]]
    x[i] = x_new[k]
    v[i] = v_new[k]
    w[i] = w_new[k]
    particles.radius[i] = r
    particles.mass[i] = m
    particles.inertia[i] = 0.4 * m * r * r
    particles.material[i] = material_new[k]
    particles.id[i] = id_new[k]
    particles.flags[i] = PARTICLE_ACTIVE
    particles.liquid[i] = liquid_new[k]
    bridges[i] = 0
    contacts.neighbour_count[i] = 0
    contacts.wall_candidate_count[i] = 0
    contacts.last_wall[i] = -1
    for h in range(contacts.wall_slot_wall.shape[0]):
        contacts.wall_slot_wall[h, i] = -1


@wp.func
def domain_face(p: wp.vec3, lower: wp.vec3, upper: wp.vec3):
    """The face of the box [lower, upper] that point p is farthest beyond (index into
    ``anomalies.DOMAIN_FACES``: x-, x+, y-, y+, z-, z+), 6 for a position that is not finite,
    or -1 inside."""
    if not (p[0] == p[0] and p[1] == p[1] and p[2] == p[2]):
        return 6
    face = int(-1)
    beyond = float(0.0)
    for k in range(3):
        if lower[k] - p[k] > beyond:
            beyond = lower[k] - p[k]
            face = 2 * k
        if p[k] - upper[k] > beyond:
            beyond = p[k] - upper[k]
            face = 2 * k + 1
    return face


@wp.kernel(enable_backward=False)
def remove_at_outlets(
    x: wp.array(dtype=wp.vec3),
    mass: wp.array(dtype=float),
    flags: wp.array(dtype=int),
    ids: wp.array(dtype=int),
    last_wall: wp.array(dtype=int),
    outlet_lower: wp.array(dtype=wp.vec3),
    outlet_upper: wp.array(dtype=wp.vec3),
    outlet_count: int,
    domain_lower: wp.vec3,
    domain_upper: wp.vec3,
    world_capacity: int,
    outlet_mass: wp.array(dtype=float),
    outlet_number: wp.array(dtype=int),
    world_anomalies: wp.array(dtype=Anomalies),
):
    """Free the slots of particles inside an outlet box or outside the domain.

    ``outlet_mass[k]``/``outlet_number[k]`` accumulate the mass [kg] and count removed by
    outlet k; index ``outlet_count`` counts particles that left the domain (lost), which are
    also anomalies: summed per domain face and per wall each last touched, and recorded.
    Each world has its own ``outlet_count + 1`` totals and its own anomaly counters.
    """
    i = wp.tid()
    if flags[i] != PARTICLE_ACTIVE:
        return
    world = i // world_capacity
    row = world * (outlet_count + 1)
    p = x[i]
    for k in range(outlet_count):
        lo = outlet_lower[k]
        hi = outlet_upper[k]
        if p[0] >= lo[0] and p[1] >= lo[1] and p[2] >= lo[2]:
            if p[0] <= hi[0] and p[1] <= hi[1] and p[2] <= hi[2]:
                flags[i] = 0
                wp.atomic_add(outlet_mass, row + k, mass[i])
                wp.atomic_add(outlet_number, row + k, 1)
                return
    face = domain_face(p, domain_lower, domain_upper)
    if face >= 0:
        flags[i] = 0
        m = mass[i]
        wp.atomic_add(outlet_mass, row + outlet_count, m)
        wp.atomic_add(outlet_number, row + outlet_count, 1)
        wall = last_wall[i]
        anomalies = world_anomalies[world]
        wp.atomic_add(anomalies.sums, SUM_LOST_FACE + face, m)
        none = anomalies.sums.shape[0] - 1
        wp.atomic_add(anomalies.sums, wp.where(wall >= 0, SUM_LOST_WALL + wall, none), m)
        record_anomaly(anomalies, LOST, ids[i], wall, p, m)


@wp.kernel(enable_backward=False)
def deactivate(slots: wp.array(dtype=int), flags: wp.array(dtype=int)):
    flags[slots[wp.tid()]] = 0


@wp.kernel(enable_backward=False)
def move_triangles(
    tri_wall: wp.array(dtype=int),
    velocity: wp.array(dtype=wp.vec3),
    angular_velocity: wp.array(dtype=wp.vec3),
    origin: wp.array(dtype=wp.vec3),
    dt: float,
    tri_a: wp.array(dtype=wp.vec3),
    tri_b: wp.array(dtype=wp.vec3),
    tri_c: wp.array(dtype=wp.vec3),
    tri_normal: wp.array(dtype=wp.vec3),
    points: wp.array(dtype=wp.vec3),
):
    """Advance the triangles of rigidly moving wall bodies by one step (exact rotation)."""
    t = wp.tid()
    b = tri_wall[t]
    w = angular_velocity[b]
    u = velocity[b] * dt
    angle = wp.length(w) * dt
    if angle == 0.0 and wp.length(u) == 0.0:
        return
    q = wp.quat_identity()
    if angle > 0.0:
        q = wp.quat_from_axis_angle(wp.normalize(w), angle)
    o = origin[b]
    a = wp.quat_rotate(q, tri_a[t] - o) + o + u
    bb = wp.quat_rotate(q, tri_b[t] - o) + o + u
    c = wp.quat_rotate(q, tri_c[t] - o) + o + u
    tri_a[t] = a
    tri_b[t] = bb
    tri_c[t] = c
    tri_normal[t] = wp.quat_rotate(q, tri_normal[t])
    points[3 * t + 0] = a
    points[3 * t + 1] = bb
    points[3 * t + 2] = c
