"""The fused step kernel: contact forces of one particle, then its integration.

One thread per particle gathers the forces of all its contacts and writes only its own state
and its own contact history (no atomics on forces: deterministic, as in Warp's DEM example),
or, with half lists (each pair listed once, by the particle of the lower id), a pair kernel
computes each pair once and adds it to both particles, and the step kernel integrates.
State is double-buffered (read ``*_in``, write ``*_out``) so the step is race-free.

Wall contacts of a particle are resolved in four passes:
1. gather every wall element closer than the radius (closest point, feature, normal);
2. match each contact to a history slot of the same wall body by normal direction; a face
   contact whose centre crossed the (zero-thickness) wall keeps the side it had, so a fast
   particle that overlaps past the mid-plane is pushed back, not through;
3. drop contacts that duplicate a closer one: contact k goes if a closer contact m has
   ``(p_k - p_m) . n_m < tol`` (k's point lies in or behind m's tangent plane). This removes
   the shared edge or vertex of coplanar or convex neighbours (no double push, no bump when
   rolling across an edge) and keeps both faces of a concave corner;
4. forces (contact and liquid bridge), and history written back in place.

With a capillary model, a wall element within the largest rupture distance is gathered too, so
that a bridge formed at contact can stretch; a bridge persists in its history slot.
"""

from functools import cache
from typing import NamedTuple

import warp as wp

from .capillary import CAPILLARY_NONE, make_capillary, rupture_distance
from .contact_laws import make_contact
from .geometry import FEATURE_FACE, closest_point_cylinder, closest_point_triangle
from .kernels_neighbors import free_wall_slot
from .sensors import Sensors, record_pair_impact, record_wall_impact, record_wall_shear
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_FAULT_COUNT,
    FLAG_HELD_STEPS,
    FLAG_HOLD,
    FLAG_REBUILD,
    FLAG_WALL_CONTACT_OVERFLOW,
    MAX_WALL_CONTACTS,
    PARTICLE_ACTIVE,
    TOUCH_BRIDGE,
    TOUCH_CONTACT,
    Contacts,
    EntryScratch,
    PairParams,
    Particles,
    StepParams,
    Walls,
    vec8f,
    vec8i,
)

_SIDE_MATCH = 0.7
"""|cos| above which a wall contact continues a history slot (about 45 deg)."""
_DEDUP_TOL = 1.0e-3
"""Tangent-plane tolerance for duplicate wall contacts, as a fraction of the radius."""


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


@wp.func
def all_finite(a: wp.vec3, b: wp.vec3, c: wp.vec3):
    """Whether every component of a, b and c is finite: their sum is NaN or infinite
    otherwise, and ``s - s`` is then not zero. (Warp's ``isfinite`` is an out-of-line call on
    the CPU, nine per contact; this is a few additions.)"""
    s = a[0] + a[1] + a[2] + b[0] + b[1] + b[2] + c[0] + c[1] + c[2]
    return s - s == 0.0


@wp.func
def best_match(slot: vec8i, match: vec8f, keep: vec8i, nc: int, c: int, kept_only: int):
    """Whether contact c matches its history slot best of all contacts (of the kept ones
    when ``kept_only``) matching that slot; ties go to the lower index."""
    for o in range(nc):
        if o != c and slot[o] == slot[c] and (kept_only == 0 or keep[o] == 1):
            if match[o] > match[c] or (match[o] == match[c] and o < c):
                return False
    return True


@wp.func
def rolling_coefficient(pairs: PairParams, k: int, r_eff: float):
    """Rolling friction coefficient of pair kind k at effective radius r_eff [m]: the
    coefficient plus the rolling length over the radius (no division where it is zero)."""
    mu_r = pairs.rolling_friction[k]
    length = pairs.rolling_length[k]
    if length != 0.0:
        mu_r += length / r_eff
    return mu_r


@wp.func
def wall_surface_velocity(walls: Walls, w: int, p: wp.vec3, n: wp.vec3):
    """Velocity [m/s] of wall body w's surface at point p (rigid motion plus belt travel)."""
    v = walls.velocity[w] + wp.cross(walls.angular_velocity[w], p - walls.origin[w])
    speed = walls.belt_speed[w]
    if speed != 0.0:
        d = walls.belt_direction[w]
        t = d - n * wp.dot(d, n)
        lt = wp.length(t)
        if lt > 1.0e-6:
            v += t * (speed / lt)
    return v


class StepKernels(NamedTuple):
    """The kernels of one step, in launch order (None where a scene's step has no such
    kernel)."""

    pairs_once: object
    """Half lists: each pair once, one thread per particle (dim: capacity)."""
    pair_entries: object
    """Split step: one thread per pair entry (dim: entries per particle, capacity)."""
    wall_entries: object
    """Split step with walls: one thread per wall candidate (dim: candidates, capacity)."""
    step: object
    """Walls, sums and integration, one thread per particle (dim: capacity)."""


@cache
def make_step_kernel(
    normal_model: int,
    rolling_model: int,
    has_walls: bool,
    capillary_model: int,
    sensing: bool = False,
    half: bool = False,
    split: bool = False,
) -> StepKernels:
    """The step kernels specialised to a scene's contact, rolling and capillary models, to
    whether it has walls and to whether it records impacts (no bridge, wall or sensor work
    where a scene has none), and to the list kind and the split.

    Full lists (``half`` False) hold each pair in both particles' lists: the step kernel
    gathers every pair from each side, no atomics. Half lists hold each pair once: the pair
    kernel computes it once and adds its force and torque to both particles atomically (on
    the CPU threads run in order, so sums are still deterministic), and the step kernel adds
    walls and integrates.

    ``split`` (full lists only) moves each pair entry and each wall candidate's closest point
    to a thread of its own (``pair_entries``, ``wall_entries``); the step kernel then sums
    the entries in list order, so results are the same bit for bit as the fused step. At a
    few thousand particles a fused thread walks dozens of entries one after another while
    the GPU idles; split, the longest thread does one entry."""
    if split and half:
        raise ValueError("the split step needs full lists")
    contact = make_contact(normal_model, rolling_model)
    capillary = make_capillary(capillary_model)
    wet = capillary_model != CAPILLARY_NONE
    rolling_c = rolling_model == 2

    @wp.func
    def candidate(
        walls: Walls, contacts: Contacts, scratch: EntryScratch, q: int, i: int, x: wp.vec3
    ):
        """Wall candidate q of particle i: as ``candidate_element`` (computed by the
        ``wall_entries`` kernel when the step is split) and its element code."""
        code = contacts.wall_candidate[q, i]
        if wp.static(split):
            b = scratch.body[q, i]
            p = scratch.point[q, i]
            n = scratch.normal[q, i]
            return p, n, scratch.distance[q, i], b >> 1, b & 1, code
        p, n, d, wb, ori = candidate_element(walls, code, x)
        return p, n, d, wb, ori, code

    @wp.func
    def wall_contacts(
        params: StepParams,
        pairs: PairParams,
        walls: Walls,
        contacts: Contacts,
        i: int,
        x: wp.vec3,
        v: wp.vec3,
        w: wp.vec3,
        r: float,
        m: float,
        inertia: float,
        mat: int,
        liquid_share: float,
        sensors: Sensors,
        scratch: EntryScratch,
    ):
        n_slots = contacts.wall_slot_wall.shape[0]
        n_cand = wp.min(contacts.wall_candidate_count[i], contacts.wall_candidate.shape[0])
        if n_cand == 0:  # no wall near (most particles; the rebuild freed their slots)
            return wp.vec3(0.0), wp.vec3(0.0), float(0.0), int(0)
        # Pass 1: gather elements within reach (the radius, plus the bridge reach when wet).
        dist = vec8f()
        px = vec8f()
        py = vec8f()
        pz = vec8f()
        nx = vec8f()
        ny = vec8f()
        nz = vec8f()
        body = vec8i()
        oriented = vec8i()
        slot = vec8i()
        keep = vec8i()
        element = vec8i()
        nc = int(0)
        reach = r
        if wp.static(wet):
            reach = r + params.bridge_reach
        for q in range(n_cand):
            p, n, d, wb, ori, code = candidate(walls, contacts, scratch, q, i, x)
            if d < reach:
                if nc < MAX_WALL_CONTACTS:
                    dist[nc] = d
                    px[nc] = p[0]
                    py[nc] = p[1]
                    pz[nc] = p[2]
                    nx[nc] = n[0]
                    ny[nc] = n[1]
                    nz[nc] = n[2]
                    body[nc] = wb
                    oriented[nc] = ori
                    element[nc] = code
                    nc += 1
                else:
                    wp.atomic_add(contacts.flags, FLAG_WALL_CONTACT_OVERFLOW, 1)

        # Pass 2: match history slots; keep the side of thin walls. A slot is one contact's
        # history: only the contact that continues it best may inherit its side, so a new
        # contact on another element of the same wall is never taken for a crossing.
        match = vec8f()
        for c in range(nc):
            n = wp.vec3(nx[c], ny[c], nz[c])
            best = int(-1)
            best_dot = float(_SIDE_MATCH)
            for h in range(n_slots):
                if contacts.wall_slot_wall[h, i] == body[c]:
                    dd = wp.abs(wp.dot(n, contacts.wall_slot_normal[h, i]))
                    if dd > best_dot:
                        best_dot = dd
                        best = h
            slot[c] = best
            match[c] = best_dot
        for c in range(nc):
            n = wp.vec3(nx[c], ny[c], nz[c])
            best = slot[c]
            if best >= 0 and oriented[c] == 0 and best_match(slot, match, keep, nc, c, 0):
                if wp.dot(n, contacts.wall_slot_normal[best, i]) < 0.0:
                    # Centre crossed the wall's mid-surface: push back to the original side.
                    nx[c] = -n[0]
                    ny[c] = -n[1]
                    nz[c] = -n[2]
                    dist[c] = -dist[c]

        # Pass 3: drop duplicates of closer contacts (shared edges and vertices), and keep
        # only elements in contact or joined by a live bridge.
        tol = _DEDUP_TOL * r
        for c in range(nc):
            keep[c] = 1
            pc = wp.vec3(px[c], py[c], pz[c])
            for o in range(nc):
                closer = dist[o] < dist[c] or (dist[o] == dist[c] and o < c)
                if o != c and closer:
                    no = wp.vec3(nx[o], ny[o], nz[o])
                    if wp.dot(pc - wp.vec3(px[o], py[o], pz[o]), no) < tol:
                        keep[c] = 0
            if dist[c] >= r:
                held = int(0)
                if wp.static(wet):
                    if slot[c] >= 0:
                        held = contacts.wall_slot_bridge[slot[c], i]
                if held == 0:
                    keep[c] = 0

        # Pass 4: forces and history.
        force = wp.vec3(0.0)
        torque = wp.vec3(0.0)
        max_ratio = float(0.0)
        bridges = int(0)
        claimed = int(0)
        for c in range(nc):
            if keep[c] == 1 and slot[c] >= 0:
                # Of the kept contacts matching a slot, the best continues it; others are new.
                if best_match(slot, match, keep, nc, c, 1):
                    claimed = claimed | (int(1) << slot[c])
                else:
                    slot[c] = -1
        for c in range(nc):
            if keep[c] == 1:
                n = wp.vec3(nx[c], ny[c], nz[c])
                p = wp.vec3(px[c], py[c], pz[c])
                overlap = r - dist[c]
                wb = body[c]
                h = slot[c]
                st = wp.vec3(0.0)
                sr = wp.vec3(0.0)
                bridged = int(0)
                fresh = h < 0  # no history: this contact starts now (an impact)
                if h >= 0:
                    st = contacts.wall_slot_spring_t[h, i]
                    sr = contacts.wall_slot_spring_r[h, i]
                    bridged = contacts.wall_slot_bridge[h, i]
                else:
                    for hh in range(n_slots):
                        if h < 0 and (claimed & (int(1) << hh)) == 0:
                            h = hh
                    if h >= 0:
                        claimed = claimed | (int(1) << h)
                    else:
                        wp.atomic_add(contacts.flags, FLAG_WALL_CONTACT_OVERFLOW, 1)
                f_cap = float(0.0)
                if wp.static(wet):
                    if overlap > 0.0 and liquid_share > 0.0:
                        bridged = 1
                    if bridged == 1:
                        s_c = rupture_distance(liquid_share, params.contact_angle)
                        if liquid_share <= 0.0 or -overlap > s_c:
                            bridged = 0
                        else:
                            f_cap = capillary(
                                -overlap,
                                liquid_share,
                                r,
                                0.0,
                                params.surface_tension,
                                params.contact_angle,
                            )
                            force -= n * f_cap
                            bridges += 1
                if overlap > 0.0:
                    lever = r - 0.5 * overlap
                    v_rel = v - wp.cross(w, n) * lever - wall_surface_velocity(walls, wb, p, n)
                    k = mat * pairs.material_count + walls.material[wb]
                    f, tq, st, sr, f_normal = contact(
                        n,
                        overlap,
                        v_rel,
                        w - walls.angular_velocity[wb],
                        lever,
                        r,
                        m,
                        inertia + m * lever * lever,
                        pairs.e_star[k],
                        pairs.g_star[k],
                        pairs.damping[k],
                        pairs.friction[k],
                        rolling_coefficient(pairs, k, r),
                        params.v_char,
                        params.eta_r,
                        params.dt,
                        st,
                        sr,
                        f_cap,
                    )
                    force += f
                    torque += tq
                    max_ratio = wp.max(max_ratio, overlap / r)
                    if wp.static(sensing):
                        tris = walls.triangle_count
                        if fresh:
                            record_wall_impact(sensors, p, element[c], tris, m, v_rel, n)
                        record_wall_shear(sensors, p, element[c], tris, f, v_rel, n, params.dt)
                else:
                    st = wp.vec3(0.0)
                    sr = wp.vec3(0.0)
                if h >= 0:
                    contacts.wall_slot_wall[h, i] = wb
                    contacts.wall_slot_normal[h, i] = n
                    contacts.wall_slot_spring_t[h, i] = st
                    contacts.wall_slot_spring_r[h, i] = sr
                    contacts.wall_slot_bridge[h, i] = bridged
        for h in range(n_slots):
            if (claimed & (int(1) << h)) == 0:
                free_wall_slot(contacts, h, i)
        return force, torque, max_ratio, bridges

    @wp.func
    def own_state(
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        i: int,
    ):
        """Particle i's position, velocity, spin, radius, mass, inertia, material and its
        share of liquid per bridge (0 when dry)."""
        share = float(0.0)
        if wp.static(wet):
            share = particles.liquid[i] / float(wp.max(bridges_in[i], 1))
        return (
            x_in[i],
            v_in[i],
            w_in[i],
            particles.radius[i],
            particles.mass[i],
            particles.inertia[i],
            particles.material[i],
            share,
        )

    @wp.func
    def pair_contact(
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        sensors: Sensors,
        i: int,
        s: int,
        j: int,
        x: wp.vec3,
        v: wp.vec3,
        w: wp.vec3,
        r: float,
        m: float,
        inertia: float,
        mat: int,
        share_i: float,
    ):
        """Entry s of particle i's list, partner j: the force and torque on i, the torque on j
        (half lists only), overlap over radius, and the entry's new state; the entry's history
        is written back in place. A partner with a non-finite state gives nothing (it is
        caught when it integrates) so that it cannot poison this particle."""
        live = contacts.touching[s, i]
        overlap = float(-1.0e30)
        delta = wp.vec3(0.0)
        dist = float(0.0)
        if particles.flags[j] == PARTICLE_ACTIVE:
            delta = x - x_in[j]
            reach = r + particles.radius[j]
            dist2 = wp.dot(delta, delta)
            measure = live != 0 or dist2 < reach * reach  # dry and apart: no root needed
            if wp.static(wet):
                measure = True  # a bridge reaches past contact
            if measure:
                dist = wp.sqrt(dist2)
                overlap = reach - dist
        if wp.static(not wet):
            if overlap <= 0.0 and live == 0:
                return wp.vec3(0.0), wp.vec3(0.0), wp.vec3(0.0), 0.0, 0  # apart, and was
        state = int(0)
        f_pair = wp.vec3(0.0)
        f_cap = float(0.0)
        n = wp.vec3(0.0)
        # The normal only where it is used: bridges (wet scenes) and contacts.
        if wp.static(wet):
            if overlap > -1.0e29 and dist > 0.0:
                n = delta * (1.0 / dist)
        elif overlap > 0.0 and dist > 0.0:
            n = delta * (1.0 / dist)
        if wp.static(wet):
            bridged = (live & TOUCH_BRIDGE) != 0 or overlap > 0.0
            if bridged and overlap > -1.0e29:
                volume = share_i + particles.liquid[j] / float(wp.max(bridges_in[j], 1))
                if volume > 0.0 and -overlap <= rupture_distance(volume, params.contact_angle):
                    f_cap = capillary(
                        -overlap,
                        volume,
                        r,
                        particles.radius[j],
                        params.surface_tension,
                        params.contact_angle,
                    )
                    f_pair = -n * f_cap
                    state = TOUCH_BRIDGE
        tq = wp.vec3(0.0)
        tq_j = wp.vec3(0.0)
        ratio = float(0.0)
        st = wp.vec3(0.0)
        sr = wp.vec3(0.0)
        if overlap > 0.0:
            rj = particles.radius[j]
            mj = particles.mass[j]
            lever_i = r - 0.5 * overlap
            lever_j = rj - 0.5 * overlap
            wj = w_in[j]
            v_rel = v - v_in[j] - wp.cross(w * lever_i + wj * lever_j, n)
            r_eff = r * rj / (r + rj)
            m_eff = m * mj / (m + mj)
            ia = inertia + m * lever_i * lever_i
            ib = particles.inertia[j] + mj * lever_j * lever_j
            i_roll = ia * ib / (ia + ib)
            k = mat * pairs.material_count + particles.material[j]
            if (live & TOUCH_CONTACT) != 0:
                st = contacts.spring_t[s, i]
                if wp.static(rolling_c):
                    sr = contacts.spring_r[s, i]
            f, tq, st, sr, f_normal = contact(
                n,
                overlap,
                v_rel,
                w - wj,
                lever_i,
                r_eff,
                m_eff,
                i_roll,
                pairs.e_star[k],
                pairs.g_star[k],
                pairs.damping[k],
                pairs.friction[k],
                rolling_coefficient(pairs, k, r_eff),
                params.v_char,
                params.eta_r,
                params.dt,
                st,
                sr,
                f_cap,
            )
            f_pair += f
            state = state | TOUCH_CONTACT
            ratio = overlap / r
            if wp.static(half):
                # j's side: the tangential force acts at the same point with j's lever, the
                # rolling torque is reversed.
                f_t = f - n * f_normal
                m_roll = tq - wp.cross(n * (-lever_i), f_t)
                tq_j = wp.cross(n * (-lever_j), f_t) - m_roll
                ratio = overlap / wp.min(r, rj)
            if wp.static(sensing):
                onset = (live & TOUCH_CONTACT) == 0
                if wp.static(not half):
                    onset = onset and i < j  # once per pair
                if onset:
                    p_c = x - n * lever_i
                    record_pair_impact(sensors, p_c, m_eff, wp.dot(v_rel, n))
        if state != 0 and not all_finite(f_pair, tq, tq_j):
            state = 0
            f_pair = wp.vec3(0.0)
            tq = wp.vec3(0.0)
            tq_j = wp.vec3(0.0)
            ratio = 0.0
        if (state & TOUCH_CONTACT) != 0:
            contacts.spring_t[s, i] = st
            if wp.static(rolling_c):
                contacts.spring_r[s, i] = sr
        elif (live & TOUCH_CONTACT) != 0:
            contacts.spring_t[s, i] = wp.vec3(0.0)
            if wp.static(rolling_c):
                contacts.spring_r[s, i] = wp.vec3(0.0)
        if state != live:
            contacts.touching[s, i] = state
        return f_pair, tq, tq_j, ratio, state

    @wp.func
    def pair_sum(
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        sensors: Sensors,
        pair_force: wp.array(dtype=wp.vec3),
        pair_torque: wp.array(dtype=wp.vec3),
        pair_bridges: wp.array(dtype=int),
        i: int,
        x: wp.vec3,
        v: wp.vec3,
        w: wp.vec3,
        r: float,
        m: float,
        inertia: float,
        mat: int,
        share_i: float,
    ):
        """Particle i's list: the sum of its pair forces and torques, its bridges and its
        largest overlap ratio. With half lists, each partner's share is added to it here."""
        force = wp.vec3(0.0)
        torque = wp.vec3(0.0)
        bridges = int(0)
        max_ratio = float(0.0)
        count = wp.min(contacts.neighbour_count[i], contacts.neighbour.shape[0])
        for s in range(count):
            j = contacts.neighbour[s, i]
            f_pair, tq, tq_j, ratio, state = pair_contact(
                params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors,
                i, s, j, x, v, w, r, m, inertia, mat, share_i,
            )  # fmt: skip
            if state != 0:
                force += f_pair
                torque += tq
                max_ratio = wp.max(max_ratio, ratio)
                if (state & TOUCH_BRIDGE) != 0:
                    bridges += 1
                if wp.static(half):
                    wp.atomic_add(pair_force, j, -f_pair)
                    wp.atomic_add(pair_torque, j, tq_j)
                    if (state & TOUCH_BRIDGE) != 0:
                        wp.atomic_add(pair_bridges, j, 1)
        return force, torque, bridges, max_ratio

    @wp.kernel(enable_backward=False, module="unique")
    def pairs_once(
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        sensors: Sensors,
        pair_force: wp.array(dtype=wp.vec3),
        pair_torque: wp.array(dtype=wp.vec3),
        pair_bridges: wp.array(dtype=int),
    ):
        """Half lists: each pair once, its force and torque added to both particles."""
        i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
            return
        x, v, w, r, m, inertia, mat, share_i = own_state(
            particles, x_in, v_in, w_in, bridges_in, i
        )
        force, torque, bridges, max_ratio = pair_sum(
            params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors,
            pair_force, pair_torque, pair_bridges, i, x, v, w, r, m, inertia, mat, share_i,
        )  # fmt: skip
        if contacts.neighbour_count[i] > 0:
            wp.atomic_add(pair_force, i, force)
            wp.atomic_add(pair_torque, i, torque)
            if bridges > 0:
                wp.atomic_add(pair_bridges, i, bridges)
        if max_ratio > 0.0:
            wp.atomic_max(contacts.max_overlap_ratio, 0, max_ratio)

    @wp.kernel(enable_backward=False, module="unique")
    def pair_entries(
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        sensors: Sensors,
        scratch: EntryScratch,
    ):
        """Split step: entry s of particle i's list, its force and torque on i kept for the
        step kernel to sum (the entry's history is updated here)."""
        s, i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
            return
        if s >= wp.min(contacts.neighbour_count[i], contacts.neighbour.shape[0]):
            return
        x, v, w, r, m, inertia, mat, share_i = own_state(
            particles, x_in, v_in, w_in, bridges_in, i
        )
        f_pair, tq, tq_j, ratio, state = pair_contact(
            params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors,
            i, s, contacts.neighbour[s, i], x, v, w, r, m, inertia, mat, share_i,
        )  # fmt: skip
        if state != 0:  # the step kernel reads only the entries that touch
            scratch.force[s, i] = f_pair
            scratch.torque[s, i] = tq
            scratch.ratio[s, i] = ratio

    @wp.kernel(enable_backward=False, module="unique")
    def wall_entries(
        particles: Particles,
        walls: Walls,
        x_in: wp.array(dtype=wp.vec3),
        contacts: Contacts,
        scratch: EntryScratch,
    ):
        """Split step: closest point of wall candidate q of particle i."""
        q, i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
            return
        if q >= wp.min(contacts.wall_candidate_count[i], contacts.wall_candidate.shape[0]):
            return
        p, n, d, wb, ori = candidate_element(walls, contacts.wall_candidate[q, i], x_in[i])
        scratch.point[q, i] = p
        scratch.normal[q, i] = n
        scratch.distance[q, i] = d
        scratch.body[q, i] = wb * 2 + ori

    @wp.kernel(enable_backward=False, module="unique")
    def step(
        # Model:
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        walls: Walls,
        # State in:
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        # Contacts (this particle's rows, updated in place):
        contacts: Contacts,
        # State out:
        x_out: wp.array(dtype=wp.vec3),
        v_out: wp.array(dtype=wp.vec3),
        w_out: wp.array(dtype=wp.vec3),
        bridges_out: wp.array(dtype=int),
        # Sensors (accumulated):
        sensors: Sensors,
        # Half lists: pair sums from ``pairs_once``, read and cleared here (else unused):
        pair_force: wp.array(dtype=wp.vec3),
        pair_torque: wp.array(dtype=wp.vec3),
        pair_bridges: wp.array(dtype=int),
        # Split step: entries from ``pair_entries`` and ``wall_entries`` (else unused):
        scratch: EntryScratch,
    ):
        i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0:  # the state carries over until the host acts
            x_out[i] = x_in[i]
            v_out[i] = v_in[i]
            w_out[i] = w_in[i]
            bridges_out[i] = bridges_in[i]
            if i == 0:
                contacts.flags[FLAG_HELD_STEPS] = contacts.flags[FLAG_HELD_STEPS] + 1
            return
        if particles.flags[i] != PARTICLE_ACTIVE:
            x_out[i] = x_in[i]
            v_out[i] = v_in[i]
            w_out[i] = w_in[i]
            bridges_out[i] = 0
            return
        x, v, w, r, m, inertia, mat, share_i = own_state(
            particles, x_in, v_in, w_in, bridges_in, i
        )
        dt = params.dt
        force = params.gravity * m
        torque = wp.vec3(0.0)
        max_ratio = float(0.0)
        bridges = int(0)

        if wp.static(half):
            # The pair kernel summed this particle's pair forces (each pair once).
            force += pair_force[i]
            torque += pair_torque[i]
            bridges = pair_bridges[i]
            pair_force[i] = wp.vec3(0.0)
            pair_torque[i] = wp.vec3(0.0)
            pair_bridges[i] = 0
        elif wp.static(split):
            # The entries' forces, summed in list order as pair_sum does (same bits).
            f = wp.vec3(0.0)
            tq = wp.vec3(0.0)
            count = wp.min(contacts.neighbour_count[i], contacts.neighbour.shape[0])
            for s in range(count):
                state = contacts.touching[s, i]
                if state != 0:
                    f += scratch.force[s, i]
                    tq += scratch.torque[s, i]
                    max_ratio = wp.max(max_ratio, scratch.ratio[s, i])
                    if (state & TOUCH_BRIDGE) != 0:
                        bridges += 1
            force += f
            torque += tq
        else:
            f, tq, bridges, max_ratio = pair_sum(
                params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors,
                pair_force, pair_torque, pair_bridges, i, x, v, w, r, m, inertia, mat, share_i,
            )  # fmt: skip
            force += f
            torque += tq

        if wp.static(has_walls):
            f, tq, ratio, wall_bridges = wall_contacts(
                params, pairs, walls, contacts, i, x, v, w, r, m, inertia, mat, share_i, sensors,
                scratch,
            )  # fmt: skip
            force += f
            torque += tq
            max_ratio = wp.max(max_ratio, ratio)
            bridges += wall_bridges

        v_new = v + force * (dt / m)
        w_new = w + torque * (dt / inertia)
        x_new = x + v_new * dt
        finite = all_finite(x_new, v_new, w_new)
        if not finite:
            # Never propagate a non-finite state: keep the old one and report the particle.
            slot = wp.atomic_add(contacts.flags, FLAG_FAULT_COUNT, 1)
            if slot < FAULT_ID_CAPACITY:
                contacts.fault_ids[slot] = i
            x_new = x
            v_new = wp.vec3(0.0)
            w_new = wp.vec3(0.0)
        x_out[i] = x_new
        v_out[i] = v_new
        w_out[i] = w_new
        bridges_out[i] = bridges
        moved = x_new - contacts.position_at_build[i]
        if wp.dot(moved, moved) > params.half_skin * params.half_skin:
            contacts.flags[FLAG_REBUILD] = 1
        if max_ratio > 0.0:
            wp.atomic_max(contacts.max_overlap_ratio, 0, max_ratio)

    return StepKernels(
        pairs_once if half else None,
        pair_entries if split else None,
        wall_entries if split and has_walls else None,
        step,
    )
