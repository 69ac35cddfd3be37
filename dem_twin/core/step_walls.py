"""Wall contacts of one particle in the step kernel, and the split step's wall kernel.

A particle's wall contacts are resolved in five passes:

1. reduce the wall candidates within reach to distinct surface features, nearest first: a
   candidate is the same feature as a nearer one when its closest point lies in or behind the
   nearer one's tangent plane (the shared edge or vertex of coplanar or convex neighbours) or
   when their normals differ by less than the crease angle (a smooth surface, concave ones
   included, cut into many triangles). A sphere on a smooth surface is then one contact
   wherever the triangles' edges fall; a crease or corner keeps a contact per face. (The
   reduction takes candidates in the order they are listed: where a nearer one arrives
   after a farther one has already absorbed a third, the third stays absorbed. That needs a
   surface curving by more than the crease angle within the reach, tighter than a particle.)
2. match each feature to a history slot of the same wall body by normal direction (history
   follows the feature, not the triangle); a triangle contact (face, edge or vertex) whose
   centre crossed the (zero-thickness) wall keeps the side it had, so a fast particle that
   overlaps past the mid-plane is pushed back, not through;
3. keep features in contact or joined by a live bridge;
4. give each kept feature its slot (continued or new), then mark impacts (contact onsets);
5. forces (contact and liquid bridge), anomalies (deep overlaps, implausible impacts), and
   history written back in place.

With a capillary model, a wall element within the largest rupture distance is gathered too, so
that a bridge formed at contact can stretch; a bridge persists in its history slot.

The split step computes each candidate's closest point in a thread of its own
(``wall_entries``); pass 1 then reads it instead of computing it. With the wall kernel
(``SolverOptions.wall_kernel``) the five passes run in a kernel of their own (``kernels_step``),
one thread per particle before the step kernel, which adds the sums it left: the step kernel
then carries neither their registers nor their local memory. There the touching contacts are
kept for a sensing kernel of their own (``step_sensing.wall_sensing``), which records them in
the same order: on sm_90 the sensors' code inlined into pass 5 had taken the wall kernel to 255
registers and 1.2 kB of spills, without it 223 and none (``tools/kernel_resources.py``).

The passes split out of ``wall_contacts`` are inlined into it, as it is into the step kernel: on
the CPU a kernel copies every struct it passes by value to a call that is not inlined, at its
entry, for every thread (idle slots too): the size of ``wall_contacts`` once tipped the
compiler's choice and the step took twice as long (BENCHMARKS.md).
"""

from functools import cache

import warp as wp

from .anomalies import DEEP_OVERLAP, DROPPED_WALL_CONTACT, Anomalies, record_anomaly
from .capillary import CAPILLARY_NONE, make_capillary, rupture_distance
from .contact_laws import make_contact
from .geometry import candidate_element
from .kernels_neighbors import free_wall_slot
from .sensors import Sensors
from .step_pairs import rolling_coefficient
from .step_sensing import keep_wall_contact, sense_wall_contact
from .types import (
    FLAG_HOLD,
    MAX_WALL_CONTACTS,
    PARTICLE_ACTIVE,
    SIDE_MATCH,
    TOUCH_BRIDGE,
    TOUCH_CONTACT,
    TOUCH_DEEP,
    Contacts,
    EntryScratch,
    PairParams,
    Particles,
    StepParams,
    Walls,
    vec8f,
    vec8i,
)

_DEDUP_TOL = 1.0e-3
"""Tangent-plane tolerance for duplicate wall contacts, as a fraction of the radius."""


@wp.func
def same_feature(
    p_near: wp.vec3, n_near: wp.vec3, p: wp.vec3, n: wp.vec3, tol: float, crease_cos: float
):
    """Whether a wall contact at p (normal n) is the same surface feature as a nearer one:
    its point lies in or behind the nearer one's tangent plane (a shared edge or vertex of
    coplanar or convex neighbours), or the normals differ by less than the crease angle (one
    smooth surface, also a concave one). Two faces of a concave crease or corner stay apart."""
    return wp.dot(p - p_near, n_near) < tol or wp.dot(n, n_near) > crease_cos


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


@wp.func(inline=True)
def match_slots(
    contacts: Contacts,
    i: int,
    r: float,
    nc: int,
    dist: vec8f,
    nx: vec8f,
    ny: vec8f,
    nz: vec8f,
    body: vec8i,
    oriented: vec8i,
):
    """Pass 2: each feature's history slot (same wall body, same side within 45 deg; -1 for
    none) and how well it matches. A thin wall's triangle whose contact was touching and
    whose centre is now past it (normal reversed, still within the radius r) is a crossing:
    it continues the slot, pushed back to the side it came from (its normal and distance
    returned reversed). A crossing ranks below any same-side match, so a feature on the far
    side of a gap (a pinch between two edges) is never taken for one."""
    n_slots = contacts.wall_slot_wall.shape[0]
    slot = vec8i()
    match = vec8f()
    for c in range(nc):
        n = wp.vec3(nx[c], ny[c], nz[c])
        best = int(-1)
        best_score = float(-2.0)
        for h in range(n_slots):
            if contacts.wall_slot_wall[h, i] == body[c]:
                dd = wp.dot(n, contacts.wall_slot_normal[h, i])
                score = float(-2.0)
                if dd > SIDE_MATCH:
                    score = dd
                elif oriented[c] == 0 and dd < -SIDE_MATCH and dist[c] < r:
                    if (contacts.wall_slot_state[h, i] & TOUCH_CONTACT) != 0:
                        score = -dd - 1.0
                if score > best_score:
                    best_score = score
                    best = h
        slot[c] = best
        match[c] = best_score
    # Only features within the radius outrank a crossing: a wet particle also gathers
    # features up to its bridge's reach that do not touch it.
    touching = vec8i()
    for c in range(nc):
        touching[c] = int(dist[c] < r)
    for c in range(nc):
        best = slot[c]
        if best >= 0 and match[c] <= 0.0 and best_match(slot, match, touching, nc, c, 1):
            nx[c] = -nx[c]
            ny[c] = -ny[c]
            nz[c] = -nz[c]
            dist[c] = -dist[c]
    return slot, match, dist, nx, ny, nz


@wp.func(inline=True)
def kept_features(contacts: Contacts, i: int, r: float, nc: int, dist: vec8f, slot: vec8i):
    """Pass 3: which features are kept (1): those in contact (nearer than the radius r) or
    joined by a live bridge."""
    keep = vec8i()
    for c in range(nc):
        keep[c] = 1
        if dist[c] >= r:
            state = int(0)
            if slot[c] >= 0:
                state = contacts.wall_slot_state[slot[c], i]
            if (state & TOUCH_BRIDGE) == 0:
                keep[c] = 0
    return keep


@wp.func(inline=True)
def assign_slots(contacts: Contacts, nc: int, slot: vec8i, match: vec8f, keep: vec8i):
    """Pass 4, slots: of the kept features matching a slot, the best continues it; the others
    take free slots (there are as many slots as kept features can be). Returns the slots, the
    kept features, the slots claimed (by bit) and the features without history (by bit)."""
    n_slots = contacts.wall_slot_wall.shape[0]
    claimed = int(0)
    for c in range(nc):
        if keep[c] == 1 and slot[c] >= 0:
            if best_match(slot, match, keep, nc, c, 1):
                claimed = claimed | (int(1) << slot[c])
            else:
                slot[c] = -1
    new = int(0)
    for c in range(nc):
        if keep[c] == 1 and slot[c] < 0:
            for hh in range(n_slots):
                if slot[c] < 0 and (claimed & (int(1) << hh)) == 0:
                    slot[c] = hh
            if slot[c] >= 0:  # always: there are MAX_WALL_CONTACTS slots
                claimed = claimed | (int(1) << slot[c])
                new = new | (int(1) << c)
            else:
                keep[c] = 0
    return slot, keep, claimed, new


@wp.func(inline=True)
def fresh_contacts(
    params: StepParams,
    contacts: Contacts,
    i: int,
    nc: int,
    slot: vec8i,
    keep: vec8i,
    new: int,
    nx: vec8f,
    ny: vec8f,
    nz: vec8f,
    body: vec8i,
):
    """Pass 4, impacts, with every slot as the last step left it: which kept features are
    impacts (1), the onset of contact with a surface no touching slot faced (rolling from one
    triangle, or one wall body, onto a flush one is not one)."""
    n_slots = contacts.wall_slot_wall.shape[0]
    fresh = vec8i()
    for c in range(nc):
        if keep[c] == 1:
            fresh[c] = 1
            if (new & (int(1) << c)) == 0:
                if (contacts.wall_slot_state[slot[c], i] & TOUCH_CONTACT) != 0:
                    fresh[c] = 0
            if fresh[c] == 1:
                n = wp.vec3(nx[c], ny[c], nz[c])
                for hh in range(n_slots):
                    wh = contacts.wall_slot_wall[hh, i]
                    if wh >= 0 and wh != body[c]:
                        if (contacts.wall_slot_state[hh, i] & TOUCH_CONTACT) != 0:
                            if wp.dot(n, contacts.wall_slot_normal[hh, i]) > params.crease_cos:
                                fresh[c] = 0
    return fresh


@cache
def make_wall_contacts(
    normal_model: int,
    rolling_model: int,
    capillary_model: int,
    sensing: bool,
    split: bool,
    sense_apart: bool = False,
):
    """``wall_contacts``: all wall contacts of one particle, specialised to the contact,
    rolling and capillary models, to whether impacts are recorded and to the split.
    ``sense_apart`` (the wall kernel): the touching contacts are kept in ``scratch.sense_*``
    for ``wall_sensing`` to record, in the same order, instead of recorded here (the sensors'
    code then weighs on neither kernel's registers with the other's)."""
    contact = make_contact(normal_model, rolling_model)
    capillary = make_capillary(capillary_model)
    wet = capillary_model != CAPILLARY_NONE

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
    def gather_features(
        params: StepParams,
        walls: Walls,
        contacts: Contacts,
        scratch: EntryScratch,
        anomalies: Anomalies,
        i: int,
        x: wp.vec3,
        r: float,
        particle_id: int,
    ):
        """Pass 1: the distinct surface features within reach (the radius, plus the bridge
        reach when wet), nearest first in each: a candidate that is the same feature as a
        nearer one (``same_feature``) is dropped, and one nearer than features it duplicates
        replaces them. So a smooth surface is one contact however finely it is tessellated,
        and a crease or corner keeps a contact per face. Beyond ``MAX_WALL_CONTACTS`` distinct
        features the nearest are kept; each one dropped within the radius (a contact lost) is
        an anomaly."""
        dist = vec8f()
        px = vec8f()
        py = vec8f()
        pz = vec8f()
        nx = vec8f()
        ny = vec8f()
        nz = vec8f()
        body = vec8i()
        oriented = vec8i()
        element = vec8i()
        nc = int(0)
        reach = r
        if wp.static(wet):
            reach = r + params.bridge_reach
        tol = _DEDUP_TOL * r
        n_cand = wp.min(contacts.wall_candidate_count[i], contacts.wall_candidate.shape[0])
        for q in range(n_cand):
            p, n, d, wb, ori, code = candidate(walls, contacts, scratch, q, i, x)
            if d < reach:
                covered = int(0)
                evict = int(0)
                for k in range(nc):
                    pk = wp.vec3(px[k], py[k], pz[k])
                    nk = wp.vec3(nx[k], ny[k], nz[k])
                    if d < dist[k] or (d == dist[k] and code < element[k]):
                        if same_feature(p, n, pk, nk, tol, params.crease_cos):
                            evict = evict | (int(1) << k)
                    elif same_feature(pk, nk, p, n, tol, params.crease_cos):
                        covered = 1
                if covered == 0:
                    if evict != 0:  # this one is nearer on the same features: they go
                        kept = int(0)
                        for k in range(nc):
                            if (evict & (int(1) << k)) == 0:
                                dist[kept] = dist[k]
                                px[kept] = px[k]
                                py[kept] = py[k]
                                pz[kept] = pz[k]
                                nx[kept] = nx[k]
                                ny[kept] = ny[k]
                                nz[kept] = nz[k]
                                body[kept] = body[k]
                                oriented[kept] = oriented[k]
                                element[kept] = element[k]
                                kept += 1
                        nc = kept
                    put = nc
                    if nc < MAX_WALL_CONTACTS:
                        nc += 1
                    else:  # full: the farthest goes if this one is nearer
                        put = int(0)
                        for k in range(nc):
                            if dist[k] > dist[put]:
                                put = k
                        dropped = d  # the one that goes: its distance and wall
                        dropped_wall = wb
                        if d < dist[put]:
                            dropped = dist[put]
                            dropped_wall = body[put]
                        else:
                            put = -1
                        if dropped < r:  # a contact lost (not a feature only within reach)
                            record_anomaly(
                                anomalies, DROPPED_WALL_CONTACT, particle_id, dropped_wall, x,
                                dropped,
                            )  # fmt: skip
                    if put >= 0:
                        dist[put] = d
                        px[put] = p[0]
                        py[put] = p[1]
                        pz[put] = p[2]
                        nx[put] = n[0]
                        ny[put] = n[1]
                        nz[put] = n[2]
                        body[put] = wb
                        oriented[put] = ori
                        element[put] = code
        return dist, px, py, pz, nx, ny, nz, body, oriented, element, nc

    @wp.func(inline=True)
    def wall_bridge(params: StepParams, overlap: float, r: float, liquid_share: float, state: int):
        """The liquid bridge of a feature at ``overlap`` [m] (negative: a gap) whose slot had
        ``state``: whether it holds (1: formed at contact, kept until the gap passes the
        rupture distance of the particle's share of liquid) and its attractive force [N]."""
        bridged = int((state & TOUCH_BRIDGE) != 0)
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
        return bridged, f_cap

    @wp.func(inline=True)
    def wall_law(
        params: StepParams,
        pairs: PairParams,
        walls: Walls,
        wb: int,
        p: wp.vec3,
        n: wp.vec3,
        overlap: float,
        v: wp.vec3,
        w: wp.vec3,
        r: float,
        m: float,
        inertia: float,
        mat: int,
        st: wp.vec3,
        sr: wp.vec3,
        f_cap: float,
        onset: int,
    ):
        """The contact law between a particle (velocity v, spin w, radius r, mass m, inertia,
        material mat) and wall body wb touching at p [m] along n by ``overlap`` [m], springs
        st and sr carried over (``onset`` 1: the contact's first step): the force and torque
        on the particle, the new springs, and the velocity relative to the wall surface and
        the surface's own velocity [m/s]."""
        lever = r - 0.5 * overlap
        v_wall = wall_surface_velocity(walls, wb, p, n)
        v_rel = v - wp.cross(w, n) * lever - v_wall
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
            pairs.damping_slope[k],
            pairs.damping_t[k],
            params.tangential_model,
            pairs.friction[k],
            rolling_coefficient(pairs, k, r),
            params.v_char,
            params.eta_r,
            params.dt,
            st,
            sr,
            f_cap,
            onset,
            params.rest_speed,
        )
        return f, tq, st, sr, v_rel, v_wall

    @wp.func(inline=True)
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
        particle_id: int,
        sensors: Sensors,
        anomalies: Anomalies,
        scratch: EntryScratch,
    ):
        """Particle i's wall contacts (the five passes): the sum of their forces and torques,
        their largest overlap ratio and their bridges; their history written back in place."""
        n_slots = contacts.wall_slot_wall.shape[0]
        if contacts.wall_candidate_count[i] == 0:  # no wall near (most particles)
            return wp.vec3(0.0), wp.vec3(0.0), float(0.0), int(0)
        dist, px, py, pz, nx, ny, nz, body, oriented, element, nc = gather_features(
            params, walls, contacts, scratch, anomalies, i, x, r, particle_id
        )
        slot, match, dist, nx, ny, nz = match_slots(
            contacts, i, r, nc, dist, nx, ny, nz, body, oriented
        )
        keep = kept_features(contacts, i, r, nc, dist, slot)
        slot, keep, claimed, new = assign_slots(contacts, nc, slot, match, keep)
        fresh = fresh_contacts(params, contacts, i, nc, slot, keep, new, nx, ny, nz, body)

        # Pass 5: forces and history, written back in place.
        force = wp.vec3(0.0)
        torque = wp.vec3(0.0)
        max_ratio = float(0.0)
        bridges = int(0)
        nearest = float(1.0e30)
        touched = int(-1)
        kept_touching = int(0)
        for c in range(nc):
            if keep[c] == 1:
                n = wp.vec3(nx[c], ny[c], nz[c])
                p = wp.vec3(px[c], py[c], pz[c])
                overlap = r - dist[c]
                wb = body[c]
                h = slot[c]
                st = wp.vec3(0.0)
                sr = wp.vec3(0.0)
                state = int(0)
                if (new & (int(1) << c)) == 0:
                    st = contacts.wall_slot_spring_t[h, i]
                    sr = contacts.wall_slot_spring_r[h, i]
                    state = contacts.wall_slot_state[h, i]
                bridged, f_cap = wall_bridge(params, overlap, r, liquid_share, state)
                if wp.static(wet):
                    if bridged == 1:
                        force -= n * f_cap
                        bridges += 1
                new_state = bridged * TOUCH_BRIDGE
                if overlap > 0.0:
                    onset = int(0)
                    if (state & TOUCH_CONTACT) == 0:
                        onset = 1
                    f, tq, st, sr, v_rel, v_wall = wall_law(
                        params, pairs, walls, wb, p, n, overlap, v, w, r, m, inertia, mat, st,
                        sr, f_cap, onset,
                    )  # fmt: skip
                    force += f
                    torque += tq
                    ratio = overlap / r
                    max_ratio = wp.max(max_ratio, ratio)
                    new_state = new_state | TOUCH_CONTACT
                    if ratio > params.overlap_limit:
                        new_state = new_state | TOUCH_DEEP
                        if (state & TOUCH_DEEP) == 0:
                            record_anomaly(anomalies, DEEP_OVERLAP, particle_id, wb, p, ratio)
                    if dist[c] < nearest:
                        nearest = dist[c]
                        touched = wb
                    if wp.static(sensing and sense_apart):
                        keep_wall_contact(
                            scratch, kept_touching, i, p, element[c], wb, v_rel, n, v_wall, f,
                            fresh[c],
                        )  # fmt: skip
                        kept_touching += 1
                    elif wp.static(sensing):
                        sense_wall_contact(
                            sensors, anomalies, p, element[c], walls.triangle_count, wb, m,
                            v_rel, n, v_wall, f, params.dt, fresh[c], particle_id, r, mat,
                            mat * pairs.material_count + walls.material[wb],
                        )  # fmt: skip
                else:
                    st = wp.vec3(0.0)
                    sr = wp.vec3(0.0)
                contacts.wall_slot_wall[h, i] = wb
                contacts.wall_slot_normal[h, i] = n
                contacts.wall_slot_spring_t[h, i] = st
                contacts.wall_slot_spring_r[h, i] = sr
                contacts.wall_slot_state[h, i] = new_state
        for h in range(n_slots):
            if (claimed & (int(1) << h)) == 0:
                free_wall_slot(contacts, h, i)
        if touched >= 0 and contacts.last_wall[i] != touched:
            contacts.last_wall[i] = touched
        if wp.static(sensing and sense_apart):
            scratch.sense_count[i] = kept_touching
        return force, torque, max_ratio, bridges

    return wall_contacts


@wp.kernel(enable_backward=False, module="unique")
def wall_entries(
    particles: Particles,
    world_walls: wp.array(dtype=Walls),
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
    walls = world_walls[i // contacts.world_capacity]
    p, n, d, wb, ori = candidate_element(walls, contacts.wall_candidate[q, i], x_in[i])
    scratch.point[q, i] = p
    scratch.normal[q, i] = n
    scratch.distance[q, i] = d
    scratch.body[q, i] = wb * 2 + ori
