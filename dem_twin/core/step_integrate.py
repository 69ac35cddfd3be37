"""Integration of one particle at the end of the step kernel: symplectic Euler from the summed
force and torque into the second state buffer, a guard that never lets a non-finite state
propagate, and the rebuild requests of the neighbour and wall-candidate lists.

Velocities are updated first and positions with the new velocities (symplectic Euler:
``v += F dt / m``, ``w += T dt / I``, ``x += v dt``), spheres only (one scalar inertia). A
particle whose new state is not finite keeps its old position, stops, and is reported by its
index (``FLAG_FAULT_COUNT``, ``Contacts.fault_ids``): the host removes it.
"""

import warp as wp

from .step_pairs import all_finite
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_FAULT_COUNT,
    FLAG_REBUILD,
    FLAG_WALL_REBUILD,
    Contacts,
    StepParams,
    world_flag,
)


@wp.func(inline=True)
def symplectic_euler(
    params: StepParams,
    contacts: Contacts,
    i: int,
    x: wp.vec3,
    v: wp.vec3,
    w: wp.vec3,
    m: float,
    inertia: float,
    force: wp.vec3,
    torque: wp.vec3,
):
    """Particle i's new position [m], velocity [m/s] and spin [rad/s] after one step under
    ``force`` [N] and ``torque`` [N m]; where any is not finite, its old position at rest,
    and the particle reported as a fault."""
    dt = params.dt
    v_new = v + force * (dt / m)
    w_new = w + torque * (dt / inertia)
    x_new = x + v_new * dt
    finite = all_finite(x_new, v_new, w_new)
    if not finite:
        slot = wp.atomic_add(contacts.flags, FLAG_FAULT_COUNT, 1)
        if slot < FAULT_ID_CAPACITY:
            contacts.fault_ids[slot] = i
        x_new = x
        v_new = wp.vec3(0.0)
        w_new = wp.vec3(0.0)
    return x_new, v_new, w_new


@wp.func(inline=True)
def request_pair_rebuild(
    params: StepParams, contacts: Contacts, world: int, i: int, x_new: wp.vec3
):
    """Flag a rebuild of the neighbour lists of ``world`` once its particle i at x_new [m]
    has moved half the skin since they were built."""
    moved = x_new - contacts.position_at_build[i]
    if wp.dot(moved, moved) > params.half_skin * params.half_skin:
        contacts.flags[world_flag(world, FLAG_REBUILD)] = 1
        contacts.flags[FLAG_REBUILD] = 1


@wp.func(inline=True)
def request_wall_rebuild(
    params: StepParams, contacts: Contacts, world: int, i: int, x_new: wp.vec3
):
    """Flag a rebuild of the wall candidates of ``world`` once its particle i at x_new [m]
    has moved half the wall skin since they were built."""
    moved = x_new - contacts.wall_position_at_build[i]
    if wp.dot(moved, moved) > params.wall_half_skin * params.wall_half_skin:
        contacts.flags[world_flag(world, FLAG_WALL_REBUILD)] = 1
        contacts.flags[FLAG_WALL_REBUILD] = 1
