"""What the step kernels record of a contact: its impact and its shear on the sensors, or, for
an impact faster than the scene allows, an anomaly.

An impact is the onset of a contact (the step kernels tell which contacts are new). It is
recorded on the impact-energy grid and the per-triangle and per-patch channels
(``sensors.py``) unless its normal approach speed exceeds what any motion in the scene allows
(``Anomalies.speed_limit``: the fastest a particle can move, twice that for two particles, plus
the wall's own speed at the point for a wall contact); such an impact is counted and recorded
as an anomaly and its energy kept out of the grid. Wall shear is recorded on every step of a
touching wall contact.

Functions that take the Sensors struct are inlined: called by value they would copy it, with
its patch grid, on every call (BENCHMARKS.md).
"""

import warp as wp

from .anomalies import IMPLAUSIBLE_IMPACT, SUM_IMPLAUSIBLE, Anomalies, record_anomaly
from .patches import patch_index
from .sensors import Sensors, record_pair_impact, record_wall_impact, record_wall_shear
from .types import EntryScratch, PairParams, Particles, Walls


@wp.func
def implausible_impact(
    anomalies: Anomalies, p: wp.vec3, wall: int, m: float, v_n: float, particle_id: int
):
    """An impact faster than any motion in the scene allows (``Anomalies.speed_limit``):
    counted and recorded, its energy kept out of the grid."""
    energy = 0.5 * m * v_n * v_n
    wp.atomic_add(anomalies.sums, SUM_IMPLAUSIBLE, energy)
    record_anomaly(anomalies, IMPLAUSIBLE_IMPACT, particle_id, wall, p, energy)


@wp.func(inline=True)
def sense_pair_impact(
    sensors: Sensors,
    anomalies: Anomalies,
    p_c: wp.vec3,
    m_eff: float,
    v_n: float,
    particle_id: int,
):
    """The impact of two particles at contact point p_c [m], effective mass m_eff [kg],
    normal relative velocity v_n [m/s] (negative: approaching): recorded, unless the two
    approach faster than twice the fastest a particle can move."""
    if -v_n > 2.0 * anomalies.speed_limit[0]:
        implausible_impact(anomalies, p_c, -1, m_eff, v_n, particle_id)
    else:
        record_pair_impact(sensors, p_c, m_eff, v_n)


@wp.func(inline=True)
def sense_wall_contact(
    sensors: Sensors,
    anomalies: Anomalies,
    p: wp.vec3,
    element: int,
    triangle_count: int,
    wall: int,
    m: float,
    v_rel: wp.vec3,
    n: wp.vec3,
    v_wall: wp.vec3,
    f: wp.vec3,
    dt: float,
    fresh: int,
    particle_id: int,
    r: float,
    mat: int,
    pair: int,
):
    """A touching wall contact at p [m] on wall element ``element`` of wall body ``wall``:
    its impact where ``fresh`` (recorded unless faster than a particle can move plus the
    wall's own speed ``v_wall`` [m/s] there), and its shear under force f [N] over the step
    dt [s]. v_rel [m/s] is the particle's velocity relative to the wall surface, n the normal
    towards the particle; r [m], mat and pair the particle's radius, material and material
    pair with the wall (for the sound model's terms)."""
    q = int(-1)  # the patch, looked up once for the impact and the shear
    if element < triangle_count:
        q = patch_index(sensors.patches, p, n, wall)
    if fresh == 1:
        v_n = wp.dot(v_rel, n)
        if -v_n > anomalies.speed_limit[0] + wp.length(v_wall):
            implausible_impact(anomalies, p, wall, m, v_n, particle_id)
        else:
            record_wall_impact(
                sensors, p, element, triangle_count, wall, m, v_rel, n, r, mat, pair, q
            )
    record_wall_shear(sensors, p, element, triangle_count, wall, f, v_rel, n, dt, q)


@wp.func(inline=True)
def keep_wall_contact(
    scratch: EntryScratch,
    k: int,
    i: int,
    p: wp.vec3,
    element: int,
    wall: int,
    v_rel: wp.vec3,
    n: wp.vec3,
    v_wall: wp.vec3,
    f: wp.vec3,
    fresh: int,
):
    """The wall kernel: particle i's k-th touching wall contact, kept for ``wall_sensing``
    (what ``sense_wall_contact`` takes that the particle does not give)."""
    scratch.sense_point[k, i] = p
    scratch.sense_velocity[k, i] = v_rel
    scratch.sense_normal[k, i] = n
    scratch.sense_wall_velocity[k, i] = v_wall
    scratch.sense_force[k, i] = f
    scratch.sense_element[k, i] = element
    scratch.sense_wall[k, i] = wall * 2 + fresh


@wp.kernel(enable_backward=False, module="unique")
def wall_sensing(
    dt: float,
    world_pairs: wp.array(dtype=PairParams),
    particles: Particles,
    world_walls: wp.array(dtype=Walls),
    world_capacity: int,
    world_sensors: wp.array(dtype=Sensors),
    world_anomalies: wp.array(dtype=Anomalies),
    scratch: EntryScratch,
):
    """After the wall kernel: the touching wall contacts it kept of the t-th particle it ran
    (``scratch.wall_particles``), recorded as ``sense_wall_contact`` records them in the step
    kernel, in the same order (on the CPU the sensors' sums then come out the same bit for
    bit)."""
    t = wp.tid()
    if t >= scratch.wall_particle_count[0]:
        return
    i = scratch.wall_particles[t]
    world = i // world_capacity
    pairs = world_pairs[world]
    walls = world_walls[world]
    sensors = world_sensors[world]
    anomalies = world_anomalies[world]
    m = particles.mass[i]
    r = particles.radius[i]
    mat = particles.material[i]
    for k in range(scratch.sense_count[i]):
        wall = scratch.sense_wall[k, i] >> 1
        sense_wall_contact(
            sensors, anomalies, scratch.sense_point[k, i], scratch.sense_element[k, i],
            walls.triangle_count, wall, m, scratch.sense_velocity[k, i],
            scratch.sense_normal[k, i], scratch.sense_wall_velocity[k, i],
            scratch.sense_force[k, i], dt, scratch.sense_wall[k, i] & 1, particles.id[i], r,
            mat, mat * pairs.material_count + walls.material[wall],
        )  # fmt: skip
