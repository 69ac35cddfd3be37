"""The step kernels of a scene, built from the concerns of one step: pair contacts
(``step_pairs``), wall contacts (``step_walls``), what the contacts record (``step_sensing``)
and the particle's integration (``step_integrate``).

One thread per particle gathers the forces of all its contacts and writes only its own state
and its own contact history, or, with half lists, a pair kernel computes each pair once and
adds it to both particles, and the step kernel adds walls and integrates (``step_pairs`` tells
the list kinds and the split step). State is double-buffered (read ``*_in``, write ``*_out``)
so the step is race-free. Slots are shared out to worlds in equal blocks
(``Contacts.world_capacity``): each thread takes its world's pair table, walls, sensors and
anomaly counters, so several worlds step in the same launches.

The model choices are compile-time constants: each factory is cached and specialised to the
constants it needs, so a scene compiles only the work it has (no bridge, wall or sensor code
where it has none).
"""

from functools import cache
from typing import NamedTuple

import warp as wp

from .anomalies import Anomalies
from .sensors import Sensors
from .step_integrate import request_pair_rebuild, request_wall_rebuild, symplectic_euler
from .step_pairs import (
    make_own_state,
    make_pair_entries,
    make_pair_sum,
    make_pairs_once,
    split_sums,
)
from .step_sensing import wall_sensing
from .step_walls import make_wall_contacts, wall_entries
from .types import (
    FLAG_HELD_STEPS,
    FLAG_HOLD,
    MAX_WALL_CONTACTS,
    PARTICLE_ACTIVE,
    Contacts,
    EntryScratch,
    PairParams,
    Particles,
    StepParams,
    Walls,
)


class StepKernels(NamedTuple):
    """The kernels of one step, in launch order (None where a scene's step has no such
    kernel)."""

    pairs_once: object
    """Half lists: each pair once, one thread per particle (dim: capacity)."""
    pair_entries: object
    """Split step: one thread per pair entry (dim: entries per particle, capacity)."""
    wall_entries: object
    """Split step with walls: one thread per wall candidate (dim: candidates, capacity)."""
    walls: object
    """The wall kernel: each particle's wall contacts, one thread per particle (dim:
    capacity)."""
    wall_sensing: object
    """The wall kernel with sensors: what its contacts record (dim: capacity)."""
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
    max_registers: int | None = None,
    wall_kernel: bool = False,
) -> StepKernels:
    """The step kernels specialised to a scene's contact, rolling and capillary models, to
    whether it has walls and to whether it records impacts (no bridge, wall or sensor work
    where a scene has none), and to the list kind and the split.

    Full lists (``half`` False) hold each pair in both particles' lists: the step kernel
    gathers every pair from each side, no atomics. Half lists hold each pair once: the pair
    kernel computes it once and adds its force and torque to both particles atomically, and
    the step kernel adds walls and integrates.

    ``split`` (full lists only) moves each pair entry and each wall candidate's closest point
    to a thread of its own (``pair_entries``, ``wall_entries``); the step kernel then sums
    the entries in list order, so results are the same bit for bit as the fused step.

    ``max_registers`` caps the registers per thread of the pair, wall and step kernels on CUDA
    (``__maxnreg__``; ``SolverOptions.step_max_registers``); None: the compiler's choice.

    ``wall_kernel`` (with walls) moves each particle's wall contacts to a kernel of their own
    (``walls``), launched before the step kernel, which adds the sums it left in the same
    order: the same results bit for bit, and a step kernel without the wall passes'
    registers and local memory."""
    if split and half:
        raise ValueError("the split step needs full lists")
    models = (normal_model, rolling_model, capillary_model, sensing)
    apart = wall_kernel and has_walls
    return StepKernels(
        make_pairs_once(*models, max_registers) if half else None,
        make_pair_entries(*models, max_registers) if split else None,
        wall_entries if split and has_walls else None,
        make_wall_step(*models, split, max_registers) if apart else None,
        wall_sensing if apart and sensing else None,
        _make_step(*models, has_walls, half, split, max_registers, apart),
    )


@cache
def _make_step(
    normal_model: int,
    rolling_model: int,
    capillary_model: int,
    sensing: bool,
    has_walls: bool,
    half: bool,
    split: bool,
    max_registers: int | None,
    walls_apart: bool,
):
    """The step kernel: a particle's pair sums (gathered here, or from the pair kernel), its
    wall contacts (resolved here, or their sums from the wall kernel), then its
    integration."""
    models = (normal_model, rolling_model, capillary_model, sensing)
    own_state = make_own_state(capillary_model)
    pair_sum = make_pair_sum(*models, half)
    wall_contacts = make_wall_contacts(*models, split)

    @wp.kernel(enable_backward=False, module="unique", cuda_max_registers=max_registers)
    def step(
        # Model:
        params: StepParams,
        world_pairs: wp.array(dtype=PairParams),
        particles: Particles,
        world_walls: wp.array(dtype=Walls),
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
        # Sensors and anomalies (accumulated), per world:
        world_sensors: wp.array(dtype=Sensors),
        world_anomalies: wp.array(dtype=Anomalies),
        # Half lists: pair sums from ``pairs_once``, read and cleared here (else unused):
        pair_force: wp.array(dtype=wp.vec3),
        pair_torque: wp.array(dtype=wp.vec3),
        pair_bridges: wp.array(dtype=int),
        # Split step: entries from ``pair_entries`` and ``wall_entries``; the wall kernel's
        # sums (else unused):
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
        world = i // contacts.world_capacity
        pairs = world_pairs[world]
        sensors = world_sensors[world]
        anomalies = world_anomalies[world]
        x, v, w, r, m, inertia, mat, share_i = own_state(
            particles, x_in, v_in, w_in, bridges_in, i
        )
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
            f, tq, bridges, max_ratio = split_sums(contacts, scratch, i)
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

        if wp.static(walls_apart):
            if contacts.wall_candidate_count[i] != 0:  # the wall kernel's sums
                force += scratch.wall_force[i]
                torque += scratch.wall_torque[i]
                max_ratio = wp.max(max_ratio, scratch.wall_ratio[i])
                bridges += scratch.wall_bridges[i]
        elif wp.static(has_walls):
            f, tq, ratio, wall_bridges = wall_contacts(
                params, pairs, world_walls[world], contacts, i, x, v, w, r, m, inertia, mat,
                share_i,
                particles.id[i], sensors, anomalies, scratch,
            )  # fmt: skip
            force += f
            torque += tq
            max_ratio = wp.max(max_ratio, ratio)
            bridges += wall_bridges

        x_new, v_new, w_new = symplectic_euler(
            params, contacts, i, x, v, w, m, inertia, force, torque
        )
        x_out[i] = x_new
        v_out[i] = v_new
        w_out[i] = w_new
        bridges_out[i] = bridges
        request_pair_rebuild(params, contacts, world, i, x_new)
        if wp.static(has_walls):
            request_wall_rebuild(params, contacts, world, i, x_new)
        if max_ratio > 0.0:
            wp.atomic_max(contacts.max_overlap_ratio, world, max_ratio)

    return step


@cache
def make_wall_step(
    normal_model: int,
    rolling_model: int,
    capillary_model: int,
    sensing: bool,
    split: bool,
    max_registers: int | None,
):
    """The wall kernel (``SolverOptions.wall_kernel``): particle i's wall contacts, as the step
    kernel resolves them (``wall_contacts``: history and sensors written in place), their
    sums left in ``scratch.wall_*`` for the step kernel to add. Thread t takes the t-th
    particle ``list_wall_particles`` listed (active, with wall candidates); the others leave
    the sums untouched (the step kernel reads them only where a particle has candidates)."""
    own_state = make_own_state(capillary_model)
    wall_contacts = make_wall_contacts(
        normal_model, rolling_model, capillary_model, sensing, split, sense_apart=True
    )

    @wp.kernel(enable_backward=False, module="unique", cuda_max_registers=max_registers)
    def wall_step(
        params: StepParams,
        world_pairs: wp.array(dtype=PairParams),
        particles: Particles,
        world_walls: wp.array(dtype=Walls),
        x_in: wp.array(dtype=wp.vec3),
        v_in: wp.array(dtype=wp.vec3),
        w_in: wp.array(dtype=wp.vec3),
        bridges_in: wp.array(dtype=int),
        contacts: Contacts,
        world_sensors: wp.array(dtype=Sensors),
        world_anomalies: wp.array(dtype=Anomalies),
        scratch: EntryScratch,
    ):
        t = wp.tid()
        if t >= scratch.wall_particle_count[0]:
            return
        i = scratch.wall_particles[t]
        world = i // contacts.world_capacity
        x, v, w, r, m, inertia, mat, share_i = own_state(
            particles, x_in, v_in, w_in, bridges_in, i
        )
        f, tq, ratio, bridges = wall_contacts(
            params, world_pairs[world], world_walls[world], contacts, i, x, v, w, r, m, inertia,
            mat, share_i, particles.id[i], world_sensors[world], world_anomalies[world], scratch,
        )  # fmt: skip
        scratch.wall_force[i] = f
        scratch.wall_torque[i] = tq
        scratch.wall_ratio[i] = ratio
        scratch.wall_bridges[i] = bridges

    return wall_step


@wp.kernel(enable_backward=False, module="unique")
def list_wall_particles(particles: Particles, contacts: Contacts, scratch: EntryScratch):
    """The wall kernel's particles (``scratch.wall_particles``, counted from a zeroed
    ``wall_particle_count``): those active with wall candidates, the step not held. In index
    order on the CPU; in any order on CUDA, where each of the wall kernel's threads writes only
    its particle's own history and sums (the sensors' float atomics sum in any order there
    anyway). Most particles of a bed have no wall near: listed, they leave the wall kernel's
    warps to those that do, rather than one busy lane in a warp of idle ones."""
    i = wp.tid()
    if contacts.flags[FLAG_HOLD] != 0 or particles.flags[i] != PARTICLE_ACTIVE:
        return
    if contacts.wall_candidate_count[i] != 0:
        scratch.wall_particles[wp.atomic_add(scratch.wall_particle_count, 0, 1)] = i


def step_scratch(old: "EntryScratch | None", state, kernels: StepKernels) -> EntryScratch:
    """The scratch of a step of ``kernels`` for ``state``'s lists (``old`` where it fits
    them): the split step's entries ([M, N] and [Q, N]), the wall kernel's sums and particle
    list ([N]), and its touching contacts for ``wall_sensing`` ([MAX_WALL_CONTACTS, N]); [1, 1]
    or [1] where the step has no such kernel."""
    split = kernels.pair_entries is not None
    m, q = (state.neighbour_capacity, state.wall_candidate_capacity) if split else (1, 1)
    if old is not None and old.force.shape[0] == m and old.point.shape[0] == q:
        return old
    n = state.capacity if kernels.walls is not None else 1
    k, kn = (MAX_WALL_CONTACTS, n) if kernels.wall_sensing is not None else (1, 1)
    e = EntryScratch()
    e.force, e.torque = state.entries(m, wp.vec3), state.entries(m, wp.vec3)
    e.ratio = state.entries(m, float)
    e.point, e.normal = state.entries(q, wp.vec3), state.entries(q, wp.vec3)
    e.distance, e.body = state.entries(q, float), state.entries(q, int)
    device = state.device
    e.wall_force, e.wall_torque = wp.zeros(n, wp.vec3, device), wp.zeros(n, wp.vec3, device)
    e.wall_ratio, e.wall_bridges = wp.zeros(n, float, device), wp.zeros(n, int, device)
    e.wall_particles, e.wall_particle_count = wp.zeros(n, int, device), wp.zeros(1, int, device)
    for name in ("point", "velocity", "normal", "wall_velocity", "force"):
        setattr(e, f"sense_{name}", wp.zeros((k, kn), wp.vec3, device))
    e.sense_element, e.sense_wall = wp.zeros((k, kn), int, device), wp.zeros((k, kn), int, device)
    e.sense_count = wp.zeros(kn, int, device)
    return e


def scratch_arrays(e: EntryScratch) -> list:
    """The arrays of a step scratch (for its device bytes; ``wp.struct`` keeps the class's
    annotations, as ``functools.update_wrapper`` does)."""
    return [getattr(e, name) for name in EntryScratch.__annotations__]
