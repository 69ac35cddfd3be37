"""Device-side data of the solver, grouped as Warp structs so kernels take few arguments.

Shapes: N = particle capacity, M = neighbour capacity per particle, Q = wall-candidate
capacity per particle, H = wall-contact slots per particle. Per-entry arrays are entry-major,
[M, N] rather than [N, M]: the threads of a warp read one entry of neighbouring particles,
which coalesces on a GPU.
"""

import warp as wp

PARTICLE_ACTIVE = wp.constant(1)
TOUCH_CONTACT = wp.constant(1)
"""Bit of ``Contacts.touching``: the surfaces overlapped at the last step (springs live)."""
TOUCH_BRIDGE = wp.constant(2)
"""Bit of ``Contacts.touching``: a liquid bridge joins the pair."""
TOUCH_DEEP = wp.constant(4)
"""Bit of ``Contacts.touching``: the overlap is beyond ``StepParams.overlap_limit`` (an anomaly,
counted once when the contact goes that deep)."""

SIDE_MATCH = wp.constant(0.7)
"""cos above which a wall contact continues a history slot on the same side (about 45 deg)."""
MAX_WALL_CONTACTS = 8
"""Distinct wall features one particle can touch in one step (a corner of three faces takes
three; more is an anomaly: the nearest are kept and the rest counted as dropped)."""
vec8f = wp.types.vector(length=MAX_WALL_CONTACTS, dtype=wp.float32)
vec8i = wp.types.vector(length=MAX_WALL_CONTACTS, dtype=wp.int32)

# Indices into Contacts.flags, the solver's device-side error and event counters: a row of
# FLAG_COUNT for the whole batch (row 0: the hold, faults, and whether any world asks for a
# build or overflowed), then one row per world (``world_flag``: its own build requests, build
# counts, list capacities and overflows), so that each world is built, sorted and grown when
# it would be alone.
FLAG_REBUILD = 0
"""1 when some particle moved more than half the skin since the last neighbour build (row 0:
in any world)."""
FLAG_NEIGHBOUR_OVERFLOW = 1
"""Largest neighbour count seen above capacity M (0 when none overflowed; row 0: any world)."""
FLAG_WALL_CANDIDATE_OVERFLOW = 2
"""Largest wall-candidate count seen above capacity Q (row 0: any world)."""
FLAG_FAULT_COUNT = 3
"""Particles whose new state was non-finite (state not written, id logged; row 0)."""
FLAG_REBUILDS = 4
"""Neighbour rebuilds so far (a world's row; counted on the device, so graphs count them)."""
FLAG_HOLD = 5
"""Nonzero: the steps hold their state until the host acts (``HOLD_SORT``, ``HOLD_OVERFLOW``;
row 0: every world holds). Inside a graph batch, where the host cannot act between steps,
this keeps every step exactly as stepping without a graph would run it."""
FLAG_HELD_STEPS = 6
"""Steps that held their state (row 0; the host runs them again)."""
FLAG_REBUILDS_AT_SORT = 7
"""``FLAG_REBUILDS`` at the world's last spatial sort."""
FLAG_WALL_REBUILD = 8
"""1 when some particle moved more than half the wall skin since the last wall-candidate
build (walls are listed with a skin of their own: see ``StepParams.wall_half_skin``; row 0:
in any world)."""
FLAG_WALL_REBUILDS = 9
"""Wall-candidate builds on their own (not part of a neighbour rebuild) so far."""
FLAG_NEIGHBOUR_CAPACITY = 10
"""The world's neighbour capacity: the list width its own run would have (the batch's lists
are as wide as its widest world's)."""
FLAG_WALL_CANDIDATE_CAPACITY = 11
"""The world's wall-candidate capacity."""
FLAG_COUNT = 12


@wp.func
def world_flag(world: int, flag: int):
    """Index into ``Contacts.flags`` of ``flag`` in the row of ``world``."""
    return (world + 1) * FLAG_COUNT + flag


HOLD_SORT = 1
"""A rebuild found the spatial sort due: the build is left to the host, which sorts."""
HOLD_OVERFLOW = 2
"""A build overflowed a list: the host grows the lists before the next step."""
FAULT_ID_CAPACITY = 64


@wp.struct
class PairParams:
    """Contact parameters per material pair, flattened ``a * material_count + b``."""

    material_count: int
    e_star: wp.array(dtype=float)
    """Effective Young's modulus E* [Pa]."""
    g_star: wp.array(dtype=float)
    """Effective shear modulus G* [Pa]."""
    damping: wp.array(dtype=float)
    """Hertz beta or linear zeta [-] for the pair's restitution."""
    damping_slope: wp.array(dtype=float)
    """Slope of the damping in the dimensionless step dt sqrt(k/m*) [-] that corrects it for
    the integrator (``restitution.damping_slope``)."""
    damping_t: wp.array(dtype=float)
    """Damping ratio of the tangential (Mindlin) dashpot [-]: the pair's damping, or 0 where
    ``solver.tangential_damping`` is off."""
    friction: wp.array(dtype=float)
    """Sliding friction mu [-]."""
    rolling_friction: wp.array(dtype=float)
    """Rolling friction mu_r [-]."""
    rolling_length: wp.array(dtype=float)
    """Rolling friction length [m] (adds rolling_length / R* to mu_r)."""


@wp.struct
class Particles:
    """Per-particle arrays that do not change within a step."""

    radius: wp.array(dtype=float)
    """Radius [m], shape [N]."""
    mass: wp.array(dtype=float)
    """Mass [kg], shape [N]."""
    inertia: wp.array(dtype=float)
    """Moment of inertia 2/5 m r^2 [kg m^2], shape [N]."""
    material: wp.array(dtype=int)
    """Material index, shape [N]."""
    flags: wp.array(dtype=int)
    """PARTICLE_ACTIVE for live slots, 0 for free slots, shape [N]."""
    liquid: wp.array(dtype=float)
    """Liquid volume carried by the particle [m^3] (moisture), shape [N]."""
    id: wp.array(dtype=int)
    """Particle id (unique over a run, kept through spatial sorts), shape [N]."""


@wp.struct
class Walls:
    """Wall bodies and their elements (triangles, planes, cylinders)."""

    material: wp.array(dtype=int)
    """Material index per wall body, shape [W]."""
    velocity: wp.array(dtype=wp.vec3)
    """Linear velocity of the body [m/s], shape [W]."""
    angular_velocity: wp.array(dtype=wp.vec3)
    """Angular velocity about ``origin`` [rad/s], shape [W]."""
    origin: wp.array(dtype=wp.vec3)
    """Reference point of the rotation [m], shape [W]."""
    belt_direction: wp.array(dtype=wp.vec3)
    """Unit direction of belt travel (zero for non-belts), shape [W]."""
    belt_speed: wp.array(dtype=float)
    """Belt surface speed [m/s] (a live input), shape [W]."""
    triangle_count: int
    tri_a: wp.array(dtype=wp.vec3)
    """Triangle vertices [m], shape [T]."""
    tri_b: wp.array(dtype=wp.vec3)
    tri_c: wp.array(dtype=wp.vec3)
    tri_normal: wp.array(dtype=wp.vec3)
    """Unit face normal (orientation irrelevant: open shells are allowed), shape [T]."""
    tri_wall: wp.array(dtype=int)
    """Wall body of each triangle, shape [T]."""
    mesh: wp.uint64
    """Warp BVH over all triangles (0 when there are none)."""
    plane_count: int
    plane_point: wp.array(dtype=wp.vec3)
    """A point on each one-sided plane [m], shape [P]."""
    plane_normal: wp.array(dtype=wp.vec3)
    """Unit normal towards the particle side, shape [P]."""
    plane_wall: wp.array(dtype=int)
    cylinder_count: int
    cyl_centre: wp.array(dtype=wp.vec3)
    """Cylinder centre (mid-length on the axis) [m], shape [C]."""
    cyl_axis: wp.array(dtype=wp.vec3)
    """Unit axis, shape [C]."""
    cyl_radius: wp.array(dtype=float)
    """Radius [m], shape [C]."""
    cyl_half_length: wp.array(dtype=float)
    """Half length [m], shape [C]."""
    cyl_inside: wp.array(dtype=int)
    """1: particles inside an open drum; 0: outside a solid roll, shape [C]."""
    cyl_wall: wp.array(dtype=int)


@wp.struct
class Contacts:
    """Neighbour lists with per-entry contact history, wall candidates and wall history."""

    neighbour: wp.array2d(dtype=int)
    """Neighbour particle index, shape [M, N]."""
    neighbour_count: wp.array(dtype=int)
    """Neighbours found at the last build (may exceed M: then FLAG_NEIGHBOUR_OVERFLOW)."""
    touching: wp.array2d(dtype=int)
    """TOUCH_CONTACT | TOUCH_BRIDGE | TOUCH_DEEP bits of the entry at the last step, shape
    [M, N]."""
    spring_t: wp.array2d(dtype=wp.vec3)
    """Tangential spring displacement [m], shape [M, N]."""
    spring_r: wp.array2d(dtype=wp.vec3)
    """Rolling spring torque [N m] (type C only, else shape [1, 1])."""
    wall_candidate: wp.array2d(dtype=int)
    """Wall element codes near each particle: triangle t, then T + plane, T + P + cylinder."""
    wall_candidate_count: wp.array(dtype=int)
    wall_slot_wall: wp.array2d(dtype=int)
    """Wall body of each wall-contact history slot, -1 when free, shape [H, N]."""
    wall_slot_normal: wp.array2d(dtype=wp.vec3)
    """Contact normal at the last step (keeps the side of thin walls), shape [H, N]."""
    wall_slot_spring_t: wp.array2d(dtype=wp.vec3)
    wall_slot_spring_r: wp.array2d(dtype=wp.vec3)
    wall_slot_state: wp.array2d(dtype=int)
    """TOUCH_CONTACT | TOUCH_BRIDGE | TOUCH_DEEP bits of the slot's contact at the last step,
    shape [H, N]."""
    last_wall: wp.array(dtype=int)
    """Wall body each particle last touched (-1: none yet), shape [N]: where a lost particle
    left from."""
    position_at_build: wp.array(dtype=wp.vec3)
    """Positions [m] at the last neighbour build (for the displacement trigger)."""
    wall_position_at_build: wp.array(dtype=wp.vec3)
    """Positions [m] at the last wall-candidate build (for its displacement trigger)."""
    flags: wp.array(dtype=int)
    """Error and event counters: row 0 the batch's, then a row per world (``FLAG_*``)."""
    world_capacity: int
    """Particle slots per world: slot i belongs to world i // world_capacity."""
    fault_ids: wp.array(dtype=int)
    """Ids of particles with non-finite state (first FAULT_ID_CAPACITY)."""
    max_overlap_ratio: wp.array(dtype=float)
    """Largest overlap / radius seen since the last reset, per world."""


@wp.struct
class EntryScratch:
    """Per-entry results of the split step (``SolverOptions.split_step``): one thread per
    list entry or wall candidate computes it, the step kernel gathers it. Shape [M, N] for
    pair entries and [Q, N] for wall candidates; [1, 1] when the step is fused. And the wall
    kernel's sums per particle (``wall_*``)."""

    force: wp.array2d(dtype=wp.vec3)
    """Force of pair entry s on its particle [N]."""
    torque: wp.array2d(dtype=wp.vec3)
    """Torque of pair entry s on its particle [N m]."""
    ratio: wp.array2d(dtype=float)
    """Overlap over radius of pair entry s (0 when not in contact)."""
    point: wp.array2d(dtype=wp.vec3)
    """Closest point of wall candidate q [m]."""
    normal: wp.array2d(dtype=wp.vec3)
    """Normal of wall candidate q towards the particle (an open shell face's own normal)."""
    distance: wp.array2d(dtype=float)
    """Distance from the particle centre to wall candidate q [m]."""
    body: wp.array2d(dtype=int)
    """Wall body of candidate q times 2, plus 1 when the element knows its side."""
    wall_force: wp.array(dtype=wp.vec3)
    """The wall kernel (``SolverOptions.wall_kernel``): the sum of particle i's wall contact
    forces [N], shape [N] ([1] without the wall kernel)."""
    wall_torque: wp.array(dtype=wp.vec3)
    """Their torque [N m]."""
    wall_ratio: wp.array(dtype=float)
    """Their largest overlap over the radius."""
    wall_bridges: wp.array(dtype=int)
    """Their liquid bridges."""
    wall_particles: wp.array(dtype=int)
    """The wall kernel's particles this step, in its first ``wall_particle_count[0]`` rows:
    those active with wall candidates (``list_wall_particles``), so that its warps hold only
    particles with wall work."""
    wall_particle_count: wp.array(dtype=int)
    """How many particles ``wall_particles`` lists, shape [1]."""
    sense_point: wp.array2d(dtype=wp.vec3)
    """The wall kernel with sensors: particle i's k-th touching wall contact (in the order the
    wall passes resolve them), kept for ``wall_sensing``: its point [m]. Shape
    [MAX_WALL_CONTACTS, N] ([1, 1] otherwise), as the other ``sense_*``."""
    sense_velocity: wp.array2d(dtype=wp.vec3)
    """The particle's velocity relative to the wall surface there [m/s]."""
    sense_normal: wp.array2d(dtype=wp.vec3)
    """The contact normal, towards the particle."""
    sense_wall_velocity: wp.array2d(dtype=wp.vec3)
    """The wall surface's own velocity there [m/s]."""
    sense_force: wp.array2d(dtype=wp.vec3)
    """The contact force on the particle [N]."""
    sense_element: wp.array2d(dtype=int)
    """The wall element (a triangle, or past the triangles an edge or vertex)."""
    sense_wall: wp.array2d(dtype=int)
    """Its wall body times 2, plus 1 for an impact (the contact's onset)."""
    sense_count: wp.array(dtype=int)
    """How many touching wall contacts particle i kept, shape [N] ([1] otherwise)."""


@wp.struct
class StepParams:
    dt: float
    """Time step [s]."""
    gravity: wp.vec3
    """Gravitational acceleration [m/s^2]."""
    half_skin: float
    """Half the neighbour-list skin [m]: the displacement that triggers a rebuild."""
    wall_half_skin: float
    """Half the wall-candidate skin [m]: the displacement that triggers a wall-candidate
    build. Smaller than the pairs' where a bridge's reach widens theirs, so that a fine wall
    mesh lists a few triangles a particle, not every one within a bridge's reach."""
    v_char: float
    """Characteristic impact speed for the linear stiffness [m/s]."""
    rest_speed: float
    """Approach speed [m/s] below which a contact's onset is a resting contact's, not an
    impact (``contact_laws.RESTING_STEPS`` times |g| dt)."""
    eta_r: float
    """Rolling viscous damping ratio for type C [-]."""
    tangential_model: int
    """``contact_laws.TANGENTIAL_MINDLIN`` or ``TANGENTIAL_MD`` (partial slip)."""
    surface_tension: float
    """Liquid surface tension gamma [N/m]."""
    contact_angle: float
    """Liquid contact angle theta [rad]."""
    bridge_reach: float
    """Largest rupture distance of any bridge [m] (how far wall bridges are looked for)."""
    crease_cos: float
    """Cosine of the crease angle: wall contacts whose normals differ by less are one smooth
    surface feature, however the surface is tessellated."""
    overlap_limit: float
    """Overlap over radius beyond which a contact is an anomaly (``TOUCH_DEEP``)."""
