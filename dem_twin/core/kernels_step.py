"""The fused step kernel: contact forces of one particle, then its integration.

One thread per particle gathers the forces of all its contacts and writes only its own state
and its own contact history (no atomics on forces: deterministic, as in Warp's DEM example),
or, with half lists (each pair listed once, by the particle of the lower id), a pair kernel
computes each pair once and adds it to both particles, and the step kernel integrates.
State is double-buffered (read ``*_in``, write ``*_out``) so the step is race-free.

Wall contacts of a particle are resolved in five passes:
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
"""

from functools import cache
from typing import NamedTuple

import warp as wp

from .anomalies import (
    DEEP_OVERLAP,
    DROPPED_WALL_CONTACT,
    IMPLAUSIBLE_IMPACT,
    SUM_IMPLAUSIBLE,
    Anomalies,
    record_anomaly,
)
from .capillary import CAPILLARY_NONE, make_capillary, rupture_distance
from .contact_laws import make_contact
from .geometry import candidate_element
from .kernels_neighbors import free_wall_slot
from .sensors import Sensors, record_pair_impact, record_wall_impact, record_wall_shear
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_FAULT_COUNT,
    FLAG_HELD_STEPS,
    FLAG_HOLD,
    FLAG_REBUILD,
    FLAG_WALL_REBUILD,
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


@wp.func
def implausible_impact(
    anomalies: Anomalies, p: wp.vec3, wall: int, m: float, v_n: float, particle_id: int
):
    """An impact faster than any motion in the scene allows (``Anomalies.speed_limit``):
    counted and recorded, its energy kept out of the grid."""
    energy = 0.5 * m * v_n * v_n
    wp.atomic_add(anomalies.sums, SUM_IMPLAUSIBLE, energy)
    record_anomaly(anomalies, IMPLAUSIBLE_IMPACT, particle_id, wall, p, energy)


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

    # Inlined: on the CPU a kernel copies every struct it passes by value to a call that is
    # not inlined, at its entry, for every thread (idle slots too): this function's size once
    # tipped the compiler's choice and the step took twice as long (BENCHMARKS.md).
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
        n_slots = contacts.wall_slot_wall.shape[0]
        if contacts.wall_candidate_count[i] == 0:  # no wall near (most particles)
            return wp.vec3(0.0), wp.vec3(0.0), float(0.0), int(0)
        dist, px, py, pz, nx, ny, nz, body, oriented, element, nc = gather_features(
            params, walls, contacts, scratch, anomalies, i, x, r, particle_id
        )

        # Pass 2: match history slots (same wall body, same side within 45 deg). A thin
        # wall's triangle whose contact was touching and whose centre is now past it (normal
        # reversed, still within the radius) is a crossing: it continues the slot, pushed back
        # to the side it came from. A crossing ranks below any same-side match, so a feature on
        # the far side of a gap (a pinch between two edges) is never taken for one.
        slot = vec8i()
        match = vec8f()
        keep = vec8i()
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

        # Pass 3: keep the elements in contact or joined by a live bridge.
        for c in range(nc):
            keep[c] = 1
            if dist[c] >= r:
                state = int(0)
                if slot[c] >= 0:
                    state = contacts.wall_slot_state[slot[c], i]
                if (state & TOUCH_BRIDGE) == 0:
                    keep[c] = 0

        # Pass 4: slots. Of the kept contacts matching a slot, the best continues it; the
        # others take free slots (there are as many slots as kept contacts can be). Then, with
        # every slot as the last step left it, which contacts are impacts: the onset of
        # contact with a surface no touching slot faced (rolling from one triangle, or one
        # wall body, onto a flush one is not one).
        claimed = int(0)
        for c in range(nc):
            if keep[c] == 1 and slot[c] >= 0:
                if best_match(slot, match, keep, nc, c, 1):
                    claimed = claimed | (int(1) << slot[c])
                else:
                    slot[c] = -1
        new = int(0)  # contacts without history, by bit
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

        # Pass 5: forces and history, written back in place.
        force = wp.vec3(0.0)
        torque = wp.vec3(0.0)
        max_ratio = float(0.0)
        bridges = int(0)
        nearest = float(1.0e30)
        touched = int(-1)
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
                            force -= n * f_cap
                            bridges += 1
                new_state = bridged * TOUCH_BRIDGE
                if overlap > 0.0:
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
                    if wp.static(sensing):
                        tris = walls.triangle_count
                        if fresh[c] == 1:
                            # An impact no faster than a particle can move plus the wall's
                            # own speed there is recorded; a faster one is an anomaly.
                            v_n = wp.dot(v_rel, n)
                            if -v_n > anomalies.speed_limit[0] + wp.length(v_wall):
                                implausible_impact(anomalies, p, wb, m, v_n, particle_id)
                            else:
                                record_wall_impact(sensors, p, element[c], tris, wb, m, v_rel, n)
                        record_wall_shear(sensors, p, element[c], tris, wb, f, v_rel, n, params.dt)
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
        anomalies: Anomalies,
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
            once = True  # events of the pair are counted from one side
            if wp.static(not half):
                once = i < j
            deep = overlap / wp.min(r, rj)
            if deep > params.overlap_limit:
                state = state | TOUCH_DEEP
                if (live & TOUCH_DEEP) == 0 and once:
                    p_c = x - n * lever_i
                    record_anomaly(anomalies, DEEP_OVERLAP, particles.id[i], -1, p_c, deep)
            if wp.static(sensing):
                if (live & TOUCH_CONTACT) == 0 and once:  # an impact: recorded, unless the
                    # two approach faster than twice the fastest a particle can move
                    v_n = wp.dot(v_rel, n)
                    p_c = x - n * lever_i
                    if -v_n > 2.0 * anomalies.speed_limit[0]:
                        implausible_impact(anomalies, p_c, -1, m_eff, v_n, particles.id[i])
                    else:
                        record_pair_impact(sensors, p_c, m_eff, v_n)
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
        anomalies: Anomalies,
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
                anomalies, i, s, j, x, v, w, r, m, inertia, mat, share_i,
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
        anomalies: Anomalies,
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
            params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors, anomalies,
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
        anomalies: Anomalies,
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
            params, pairs, particles, x_in, v_in, w_in, bridges_in, contacts, sensors, anomalies,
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
        # Sensors and anomalies (accumulated):
        sensors: Sensors,
        anomalies: Anomalies,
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
                anomalies, pair_force, pair_torque, pair_bridges, i, x, v, w, r, m, inertia, mat,
                share_i,
            )  # fmt: skip
            force += f
            torque += tq

        if wp.static(has_walls):
            f, tq, ratio, wall_bridges = wall_contacts(
                params, pairs, walls, contacts, i, x, v, w, r, m, inertia, mat, share_i,
                particles.id[i], sensors, anomalies, scratch,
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
        if wp.static(has_walls):
            moved = x_new - contacts.wall_position_at_build[i]
            if wp.dot(moved, moved) > params.wall_half_skin * params.wall_half_skin:
                contacts.flags[FLAG_WALL_REBUILD] = 1
        if max_ratio > 0.0:
            wp.atomic_max(contacts.max_overlap_ratio, 0, max_ratio)

    return StepKernels(
        pairs_once if half else None,
        pair_entries if split else None,
        wall_entries if split and has_walls else None,
        step,
    )
