"""Particle-pair contacts of the step: each entry of a particle's neighbour list (its contact
force and liquid bridge, its history written back in place), the sum over the list, and the
two pair kernels.

Full lists hold each pair in both particles' lists: the step kernel gathers every pair from
each side, one thread per particle writing only its own force and its own history (no atomics
on forces: deterministic, as in Warp's DEM example). Half lists hold each pair once, in the
list of the particle of the lower id: ``pairs_once`` computes it once and adds its force and
torque to both particles atomically (on the CPU threads run in order, so sums are still
deterministic), and the step kernel adds walls and integrates.

The split step (full lists only) gives each pair entry a thread of its own (``pair_entries``);
the step kernel then sums the entries in list order (``split_sums``), so results are the same
bit for bit as the fused step. At a few thousand particles a fused thread walks dozens of
entries one after another while the GPU idles; split, the longest thread does one entry.

The functions that depend on the scene's models are built by factories, each cached and
specialised to the constants it needs (no bridge or sensor work where a scene has none).
The parts split out of ``pair_contact`` take structs and are inlined into it: on the CPU a
call that is not inlined copies every struct it takes by value (BENCHMARKS.md).
"""

from functools import cache

import warp as wp

from .anomalies import DEEP_OVERLAP, Anomalies, record_anomaly
from .capillary import CAPILLARY_NONE, make_capillary, rupture_distance
from .contact_laws import ROLLING_C, make_contact
from .sensors import Sensors
from .step_sensing import sense_pair_impact
from .types import (
    FLAG_HOLD,
    PARTICLE_ACTIVE,
    TOUCH_BRIDGE,
    TOUCH_CONTACT,
    TOUCH_DEEP,
    Contacts,
    EntryScratch,
    PairParams,
    Particles,
    StepParams,
)


@wp.func
def all_finite(a: wp.vec3, b: wp.vec3, c: wp.vec3):
    """Whether every component of a, b and c is finite: their sum is NaN or infinite
    otherwise, and ``s - s`` is then not zero. (Warp's ``isfinite`` is an out-of-line call on
    the CPU, nine per contact; this is a few additions.)"""
    s = a[0] + a[1] + a[2] + b[0] + b[1] + b[2] + c[0] + c[1] + c[2]
    return s - s == 0.0


@wp.func
def rolling_coefficient(pairs: PairParams, k: int, r_eff: float):
    """Rolling friction coefficient of pair kind k at effective radius r_eff [m]: the
    coefficient plus the rolling length over the radius (no division where it is zero)."""
    mu_r = pairs.rolling_friction[k]
    length = pairs.rolling_length[k]
    if length != 0.0:
        mu_r += length / r_eff
    return mu_r


@wp.func(inline=True)
def split_sums(contacts: Contacts, scratch: EntryScratch, i: int):
    """Split step: the forces and torques of particle i's touching entries (from
    ``pair_entries``), its bridges and its largest overlap ratio, summed in list order as
    ``pair_sum`` sums them (the same bits)."""
    f = wp.vec3(0.0)
    tq = wp.vec3(0.0)
    bridges = int(0)
    max_ratio = float(0.0)
    count = wp.min(contacts.neighbour_count[i], contacts.neighbour.shape[0])
    for s in range(count):
        state = contacts.touching[s, i]
        if state != 0:
            f += scratch.force[s, i]
            tq += scratch.torque[s, i]
            max_ratio = wp.max(max_ratio, scratch.ratio[s, i])
            if (state & TOUCH_BRIDGE) != 0:
                bridges += 1
    return f, tq, bridges, max_ratio


@cache
def make_own_state(capillary_model: int):
    """``own_state``: a particle's state as the step reads it, its liquid share only where
    the scene is wet."""
    wet = capillary_model != CAPILLARY_NONE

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

    return own_state


@cache
def make_pair_contact(
    normal_model: int, rolling_model: int, capillary_model: int, sensing: bool, half: bool
):
    """``pair_contact``: one entry of a particle's list, specialised to the contact, rolling
    and capillary models, to whether impacts are recorded and to the list kind."""
    contact = make_contact(normal_model, rolling_model)
    capillary = make_capillary(capillary_model)
    wet = capillary_model != CAPILLARY_NONE
    rolling_c = rolling_model == ROLLING_C

    @wp.func(inline=True)
    def separation(
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        j: int,
        x: wp.vec3,
        r: float,
        live: int,
    ):
        """Overlap [m] of the particle at x (radius r [m]) with partner j (negative: a gap;
        -1e30 where not measured: j inactive, or dry and apart) and the unit normal from j
        to it, only where it is used (bridges in wet scenes, and contacts)."""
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
        n = wp.vec3(0.0)
        if wp.static(wet):
            if overlap > -1.0e29 and dist > 0.0:
                n = delta * (1.0 / dist)
        elif overlap > 0.0 and dist > 0.0:
            n = delta * (1.0 / dist)
        return overlap, n

    @wp.func(inline=True)
    def pair_bridge(
        params: StepParams,
        particles: Particles,
        bridges_in: wp.array(dtype=int),
        j: int,
        live: int,
        overlap: float,
        r: float,
        share_i: float,
    ):
        """The liquid bridge with partner j: whether it holds (formed at contact, kept until
        the gap passes the rupture distance of the two shares of liquid) and its attractive
        force [N]."""
        held = False
        f_cap = float(0.0)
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
                held = True
        return held, f_cap

    @wp.func(inline=True)
    def pair_law(
        params: StepParams,
        pairs: PairParams,
        particles: Particles,
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        j: int,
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
        material mat) and partner j touching at ``overlap`` [m] along n, springs st and sr
        carried over (``onset`` 1: the contact's first step): the force and torque on the
        particle, the torque on j (half lists only: the tangential force acts at the same
        point with j's lever, the rolling torque is reversed), the new springs, and the
        relative velocity [m/s], effective mass [kg] and lever [m] that an impact is recorded
        with."""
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
            pairs.damping_slope[k],
            pairs.damping_t[k],
            params.tangential_model,
            pairs.friction[k],
            rolling_coefficient(pairs, k, r_eff),
            params.v_char,
            params.eta_r,
            params.dt,
            st,
            sr,
            f_cap,
            onset,
            params.rest_speed,
        )
        tq_j = wp.vec3(0.0)
        if wp.static(half):
            f_t = f - n * f_normal
            m_roll = tq - wp.cross(n * (-lever_i), f_t)
            tq_j = wp.cross(n * (-lever_j), f_t) - m_roll
        return f, tq, tq_j, st, sr, v_rel, m_eff, lever_i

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
        overlap, n = separation(particles, x_in, j, x, r, live)
        if wp.static(not wet):
            if overlap <= 0.0 and live == 0:
                return wp.vec3(0.0), wp.vec3(0.0), wp.vec3(0.0), 0.0, 0  # apart, and was
        state = int(0)
        f_pair = wp.vec3(0.0)
        f_cap = float(0.0)
        if wp.static(wet):
            held, f_cap = pair_bridge(params, particles, bridges_in, j, live, overlap, r, share_i)
            if held:
                f_pair = -n * f_cap
                state = TOUCH_BRIDGE
        tq = wp.vec3(0.0)
        tq_j = wp.vec3(0.0)
        ratio = float(0.0)
        st = wp.vec3(0.0)
        sr = wp.vec3(0.0)
        if overlap > 0.0:
            onset = int(1)
            if (live & TOUCH_CONTACT) != 0:
                onset = 0
                st = contacts.spring_t[s, i]
                if wp.static(rolling_c):
                    sr = contacts.spring_r[s, i]
            f, tq, tq_j, st, sr, v_rel, m_eff, lever_i = pair_law(
                params, pairs, particles, v_in, w_in, j, n, overlap, v, w, r, m, inertia, mat,
                st, sr, f_cap, onset,
            )  # fmt: skip
            f_pair += f
            state = state | TOUCH_CONTACT
            rj = particles.radius[j]
            ratio = overlap / r
            if wp.static(half):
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
                if (live & TOUCH_CONTACT) == 0 and once:  # an impact
                    v_n = wp.dot(v_rel, n)
                    p_c = x - n * lever_i
                    sense_pair_impact(sensors, anomalies, p_c, m_eff, v_n, particles.id[i])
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

    return pair_contact


@cache
def make_pair_sum(
    normal_model: int, rolling_model: int, capillary_model: int, sensing: bool, half: bool
):
    """``pair_sum``: a particle's whole list, specialised as ``make_pair_contact``."""
    pair_contact = make_pair_contact(normal_model, rolling_model, capillary_model, sensing, half)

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

    return pair_sum


@cache
def make_pairs_once(
    normal_model: int,
    rolling_model: int,
    capillary_model: int,
    sensing: bool,
    max_registers: int | None = None,
):
    """The half-list pair kernel, specialised as ``make_pair_contact``."""
    own_state = make_own_state(capillary_model)
    pair_sum = make_pair_sum(normal_model, rolling_model, capillary_model, sensing, True)

    @wp.kernel(enable_backward=False, module="unique", cuda_max_registers=max_registers)
    def pairs_once(
        params: StepParams,
        world_pairs: wp.array(dtype=PairParams),
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        world_sensors: wp.array(dtype=Sensors),
        world_anomalies: wp.array(dtype=Anomalies),
        pair_force: wp.array(dtype=wp.vec3),
        pair_torque: wp.array(dtype=wp.vec3),
        pair_bridges: wp.array(dtype=int),
    ):
        """Half lists: each pair once, its force and torque added to both particles."""
        i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
            return
        world = i // contacts.world_capacity
        pairs = world_pairs[world]
        sensors = world_sensors[world]
        anomalies = world_anomalies[world]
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
            wp.atomic_max(contacts.max_overlap_ratio, world, max_ratio)

    return pairs_once


@cache
def make_pair_entries(
    normal_model: int,
    rolling_model: int,
    capillary_model: int,
    sensing: bool,
    max_registers: int | None = None,
):
    """The split step's pair kernel (full lists), specialised as ``make_pair_contact``."""
    own_state = make_own_state(capillary_model)
    pair_contact = make_pair_contact(normal_model, rolling_model, capillary_model, sensing, False)

    @wp.kernel(enable_backward=False, module="unique", cuda_max_registers=max_registers)
    def pair_entries(
        params: StepParams,
        world_pairs: wp.array(dtype=PairParams),
        particles: Particles,
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        world_sensors: wp.array(dtype=Sensors),
        world_anomalies: wp.array(dtype=Anomalies),
        scratch: EntryScratch,
    ):
        """Split step: entry s of particle i's list, its force and torque on i kept for the
        step kernel to sum (the entry's history is updated here)."""
        s, i = wp.tid()
        if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
            return
        if s >= wp.min(contacts.neighbour_count[i], contacts.neighbour.shape[0]):
            return
        world = i // contacts.world_capacity
        pairs = world_pairs[world]
        sensors = world_sensors[world]
        anomalies = world_anomalies[world]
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

    return pair_entries
