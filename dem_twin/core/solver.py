"""The solver: particle state on a device, neighbour lists, and the step loop.

Host wrappers only: every kernel lives in a ``kernels_*`` module. A step is one launch of the
fused step kernel (forces and integration) plus, when some particle moved more than half the
skin since the last build, a neighbour rebuild. A batch of steps is captured once as a graph,
with the rebuild as a conditional node (``wp.capture_if``), so the host neither launches nor
synchronises per step: a CUDA graph on the GPU, and on the CPU Warp's recorded operation
stream, replayed in C++ (which spares the Python argument packing of every launch: several
times faster on small scenes, BENCHMARKS.md).
"""

import logging
import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from . import kernels_neighbors as kn
from . import kernels_particles as kp
from .anomalies import AnomalyWindow, make_anomalies, read_and_reset
from .kernels_step import make_step_kernel
from .model import Model
from .patches import build_layout
from .sensors import GridSpec, make_sensors
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_COUNT,
    FLAG_FAULT_COUNT,
    FLAG_HELD_STEPS,
    FLAG_HOLD,
    FLAG_NEIGHBOUR_OVERFLOW,
    FLAG_REBUILD,
    FLAG_REBUILDS,
    FLAG_REBUILDS_AT_SORT,
    FLAG_WALL_CANDIDATE_OVERFLOW,
    FLAG_WALL_REBUILD,
    FLAG_WALL_REBUILDS,
    HOLD_OVERFLOW,
    MAX_WALL_CONTACTS,
    TOUCH_CONTACT,
    Contacts,
    EntryScratch,
    Particles,
    StepParams,
)

log = logging.getLogger(__name__)

GRAPH_STEPS = 64
"""Largest graph on CUDA [steps]: longer batches replay it repeatedly."""
CPU_GRAPH_STEPS = 8
"""Largest graph on the CPU [steps]. Recording a step takes milliseconds there and replaying a
graph tens of microseconds, so short graphs pay back sooner (feeder events cut batches, and a
capture follows each growth of the lists)."""


class ContactOverflowError(RuntimeError):
    """A fixed-capacity contact buffer overflowed and could not be grown."""


class NonFiniteStateError(RuntimeError):
    """Some particles reached a non-finite state (they were frozen and deactivated)."""

    def __init__(self, message: str, particle_ids: list[int]):
        super().__init__(message)
        self.particle_ids = particle_ids


@dataclass
class SolverOptions:
    dt: float
    """Time step [s]."""
    skin: float
    """Neighbour-list skin [m]: pairs closer than r_i + r_j + skin are listed."""
    max_radius: float
    """Largest particle radius the scene can hold [m] (sets the cell size)."""
    wall_skin: float | None = None
    """Wall-candidate skin [m] (None: the pairs' skin): wall elements within r + half of it
    are listed, rebuilt when a particle has moved half of it."""
    neighbour_capacity: int = 24
    wall_candidate_capacity: int = 16
    sort_interval: int = 50
    """Spatially sort particles every this many neighbour rebuilds (0: never)."""
    domain_lower: tuple = (-1e3, -1e3, -1e3)
    """Particles leaving this box [m] are removed and counted as lost."""
    domain_upper: tuple = (1e3, 1e3, 1e3)
    outlets: tuple = ()
    """Outlet boxes ((lower xyz), (upper xyz)) [m] that remove particles."""
    grid: GridSpec | None = None
    """Impact-energy grid; None records nothing."""
    bridge_reach: float = 0.0
    """Largest liquid-bridge rupture distance [m]; the skin must not be smaller."""
    crease_angle: float = 20.0
    """Wall contacts whose normals differ by less than this [deg] are one smooth surface
    feature (see ``kernels_step``): above the facet angles of a CAD export of a curved liner,
    below the bends of a chute's plates."""
    overlap_limit: float = 0.5
    """Overlap over radius beyond which a contact is counted as an anomaly [-]."""
    entry_major: bool = False
    """Store per-contact arrays entry-major instead of particle-major (see
    ``Solver._entries``); off until a GPU measurement shows it pays."""
    half_lists: bool | None = None
    """List each pair once (by the lower id) and compute it once, adding its force to both
    particles atomically; None: on the CPU (where this halves the pair work and stays
    deterministic), not on CUDA (where the step gathers each pair from both sides)."""
    split_step: bool | None = None
    """Give each pair entry and wall candidate a thread of its own, before the step kernel
    sums them (full lists only; the same results bit for bit, see ``make_step_kernel``).
    None: on CUDA for up to ``SPLIT_STEP_MAX_CAPACITY`` particle slots, else not. Measured on
    an H100 (BENCHMARKS.md): 2.05 times faster on the live 633 chute (8,000 slots, 2,300
    particles, where one fused thread walks dozens of entries while the GPU idles), 2.1 and
    3.2 times slower on the dense bed at 100k and 1M. On the CPU it is much slower."""


SPLIT_STEP_MAX_CAPACITY = 16_000
"""Largest capacity that gets the split step by default on CUDA: twice the measured 8,000
slots where it pays (the crossover, between that and 100k where it loses, is not measured)."""


def _copy_entries(dst: wp.array, src: wp.array) -> None:
    """Copy a per-entry array (``Solver._entries``) into another of the same shape."""
    if not src.is_contiguous:  # particle-major: copy the contiguous storage
        dst, src = dst.transpose(), src.transpose()
    wp.copy(dst, src)


class Solver:
    """Particles in fixed-capacity slots on one device, advanced by ``step``."""

    def __init__(self, model: Model, capacity: int, options: SolverOptions):
        if capacity < 1:
            raise ValueError("particle capacity must be at least 1")
        if options.bridge_reach > options.skin:
            raise ValueError(
                f"skin {options.skin} m is shorter than the bridge rupture distance "
                f"{options.bridge_reach} m: bridges would break at neighbour rebuilds"
            )
        self.model = model
        self.options = options
        self.capacity = capacity
        self.device = model.device
        self.step_count = 0
        self._next_id = 0
        self.holds = 0
        """Times graph steps held their state for the host to sort or grow the lists."""
        self.held_steps = 0
        """Steps that held (and ran again once the host had acted; see ``FLAG_HOLD``)."""
        spec = model.spec
        grid = options.grid
        tris = (spec.triangles, spec.triangle_wall) if grid else ([], [])
        self.patch_layout = build_layout(*tris, grid.patch_size if grid else 1.0)
        """The surface patches of the wall meshes (``patches.py``)."""
        self.sensors = make_sensors(
            options.grid, len(spec.triangles), len(spec.walls), self.device, self.patch_layout
        )
        """Impact-energy grid, per-triangle and per-patch accumulators (``sensors.py``)."""
        self.anomalies = make_anomalies(len(model.spec.walls), self.device)
        """Deep overlaps, implausible impacts, dropped wall contacts, lost particles."""
        half = options.half_lists
        self.half_lists = (not self.device.is_cuda) if half is None else bool(half)
        """Each pair listed and computed once (see ``SolverOptions.half_lists``)."""
        split = options.split_step
        if split is None:
            split = self.device.is_cuda and not self.half_lists
            split = split and capacity <= SPLIT_STEP_MAX_CAPACITY
        if split and self.half_lists:
            raise ValueError("the split step needs full lists (half_lists=False)")
        self.split_step = bool(split)
        """Pair entries and wall candidates in threads of their own (see ``SolverOptions``)."""
        self._kernels = make_step_kernel(
            model.normal_model,
            model.rolling_model,
            model.has_walls,
            model.capillary_model,
            options.grid is not None,
            self.half_lists,
            self.split_step,
        )
        self._moving_mesh = self._has_moving_mesh()
        self._allocate_particles()
        self._allocate_contacts(options.neighbour_capacity, options.wall_candidate_capacity)
        self._allocate_grid()
        self._allocate_outlets()
        self.params = StepParams()
        self.params.dt = options.dt
        self.params.gravity = wp.vec3(*model.spec.gravity)
        self.params.half_skin = 0.5 * options.skin
        self.params.wall_half_skin = 0.5 * (options.wall_skin or options.skin)
        self.params.v_char = model.spec.characteristic_velocity
        self.params.eta_r = model.spec.rolling_damping
        self.params.surface_tension = model.spec.surface_tension
        self.params.contact_angle = model.spec.contact_angle
        self.params.bridge_reach = options.bridge_reach
        self.params.crease_cos = math.cos(math.radians(options.crease_angle))
        self.params.overlap_limit = options.overlap_limit
        self._graphs: dict[int, object] = {}
        """Graphs by the (even, power-of-two) number of steps each replays."""
        self._graphs_failed = False
        self._graph_steps = GRAPH_STEPS if self.device.is_cuda else CPU_GRAPH_STEPS
        self.overflow_events = 0
        """Builds that overflowed a contact list (grown since)."""

    # ----------------------------------------------------------------------------- allocation
    def _zeros(self, shape, dtype):
        return wp.zeros(shape, dtype=dtype, device=self.device)

    def _entries(self, m: int, dtype, fill=0):
        """A per-entry array (m entries per particle), indexed [entry, particle] in kernels.

        Particle-major storage (the default), seen through a transposed view, keeps one
        particle's entries in shared cache lines: 1.47 times faster on the CPU than
        entry-major (BENCHMARKS.md). Entry-major storage should coalesce a warp's loads on CUDA
        (its threads read one entry of neighbouring particles); ``dem-twin bench --layout``
        measures it. Results are the same either way.
        """
        n = self.capacity
        if self.options.entry_major:
            return wp.full((m, n), fill, dtype=dtype, device=self.device)
        return wp.full((n, m), fill, dtype=dtype, device=self.device).transpose()

    def _allocate_particles(self) -> None:
        n = self.capacity
        self.x = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.v = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.w = [self._zeros(n, wp.vec3), self._zeros(n, wp.vec3)]
        self.bridges = [self._zeros(n, int), self._zeros(n, int)]
        """Liquid bridges per particle at the last step (double-buffered)."""
        k = n if self.half_lists else 1
        self._pair_sums = (self._zeros(k, wp.vec3), self._zeros(k, wp.vec3), self._zeros(k, int))
        """Half lists: force, torque and bridges of each particle's pairs, summed by the pair
        kernel and cleared by the step kernel."""
        self.particles = Particles()
        self.particles.radius = self._zeros(n, float)
        self.particles.mass = self._zeros(n, float)
        self.particles.inertia = self._zeros(n, float)
        self.particles.material = self._zeros(n, int)
        self.particles.flags = self._zeros(n, int)
        self.particles.liquid = self._zeros(n, float)
        self.particles.id = self._zeros(n, int)
        self.ids = self.particles.id
        self._density = wp.array(self.model.material_density, dtype=float, device=self.device)

    def _allocate_contacts(self, m: int, q: int) -> None:
        n, h = self.capacity, MAX_WALL_CONTACTS  # a slot for every feature a particle keeps
        rolling_c = self.model.rolling_model == 2
        c = Contacts()
        c.neighbour = self._entries(m, int)
        c.neighbour_count = self._zeros(n, int)
        c.touching = self._entries(m, int)
        c.spring_t = self._entries(m, wp.vec3)
        c.spring_r = self._entries(m, wp.vec3) if rolling_c else self._zeros((1, 1), wp.vec3)
        c.wall_candidate = self._entries(q, int)
        c.wall_candidate_count = self._zeros(n, int)
        c.wall_slot_wall = self._entries(h, int, fill=-1)
        c.wall_slot_normal = self._entries(h, wp.vec3)
        c.wall_slot_spring_t = self._entries(h, wp.vec3)
        c.wall_slot_spring_r = self._entries(h, wp.vec3)
        c.wall_slot_state = self._entries(h, int)
        c.last_wall = wp.full(n, -1, dtype=int, device=self.device)
        c.position_at_build = self._zeros(n, wp.vec3)
        c.wall_position_at_build = self._zeros(n, wp.vec3)
        c.flags = self._zeros(FLAG_COUNT, int)
        c.fault_ids = self._zeros(FAULT_ID_CAPACITY, int)
        c.max_overlap_ratio = self._zeros(1, float)
        self.contacts = c
        e = EntryScratch()
        mm, qq = (m, q) if self.split_step else (1, 1)
        e.force, e.torque = self._entries(mm, wp.vec3), self._entries(mm, wp.vec3)
        e.ratio = self._entries(mm, float)
        e.point, e.normal = self._entries(qq, wp.vec3), self._entries(qq, wp.vec3)
        e.distance, e.body = self._entries(qq, float), self._entries(qq, int)
        self.scratch = e
        # History as it was before a rebuild (the rebuild reads it to carry springs over).
        self._prev = {
            "neighbour": self._entries(m, int),
            "count": self._zeros(n, int),
            "touching": self._entries(m, int),
            "spring_t": self._entries(m, wp.vec3),
            "spring_r": self._entries(m, wp.vec3) if rolling_c else self._zeros((1, 1), wp.vec3),
        }
        self._row_identity = wp.array(np.arange(n, dtype=np.int32), dtype=int, device=self.device)
        self._row_of = self._row_identity
        self._id_before_sort = self.ids
        self._rebuild_flag = c.flags[FLAG_REBUILD : FLAG_REBUILD + 1]
        self._wall_rebuild_flag = c.flags[FLAG_WALL_REBUILD : FLAG_WALL_REBUILD + 1]

    def _allocate_grid(self) -> None:
        n = self.capacity
        self.cell_size = 2.0 * self.options.max_radius + self.options.skin
        table = 1
        while table < 2 * n:
            table *= 2
        self._table_mask = table - 1
        self._grid_origin = wp.vec3(0.0, 0.0, 0.0)
        self._keys = self._zeros(2 * n, int)
        self._order = self._zeros(2 * n, int)
        self._cells = self._zeros(n, wp.vec3i)
        self._cell_start = self._zeros(table, int)
        self._cell_end = self._zeros(table, int)

    def _allocate_outlets(self) -> None:
        boxes = self.options.outlets
        lower = np.array([b[0] for b in boxes] or [(0, 0, 0)], dtype=np.float32)
        upper = np.array([b[1] for b in boxes] or [(0, 0, 0)], dtype=np.float32)
        self._outlet_lower = wp.array(lower, dtype=wp.vec3, device=self.device)
        self._outlet_upper = wp.array(upper, dtype=wp.vec3, device=self.device)
        self.outlet_mass = self._zeros(len(boxes) + 1, float)
        self.outlet_number = self._zeros(len(boxes) + 1, int)

    def _has_moving_mesh(self) -> bool:
        spec = self.model.spec
        moving = {
            k
            for k, b in enumerate(spec.walls)
            if np.any(np.asarray(b.velocity) != 0) or np.any(np.asarray(b.angular_velocity) != 0)
        }
        return bool(moving & set(np.asarray(spec.triangle_wall).tolist()))

    # ----------------------------------------------------------------------------- particles
    def free_slots(self) -> np.ndarray:
        """Indices of unused particle slots."""
        return np.flatnonzero(self.particles.flags.numpy() == 0)

    def add_particles(
        self, position, velocity, angular_velocity, radius, material, liquid=None
    ) -> np.ndarray:
        """Insert particles into free slots; returns their ids.

        Args:
            position, velocity, angular_velocity: shape [k, 3] [m], [m/s], [rad/s].
            radius: shape [k] [m].
            material: shape [k] material indices.
            liquid: shape [k] liquid volume each carries [m^3] (default dry).
        """
        position = np.asarray(position, dtype=np.float32).reshape(-1, 3)
        k = len(position)
        if k == 0:
            return np.zeros(0, dtype=np.int64)
        radius = np.asarray(radius, dtype=np.float32).reshape(k)
        material = np.asarray(material, dtype=np.int32).reshape(k)
        if np.any(radius <= 0) or np.any(radius > self.options.max_radius * (1 + 1e-6)):
            raise ValueError(f"particle radii must be in (0, {self.options.max_radius}] m")
        if np.any(material < 0) or np.any(material >= self.model.material_count):
            raise ValueError("particle material index out of range")
        free = self.free_slots()
        if len(free) < k:
            raise RuntimeError(f"particle capacity {self.capacity} exhausted ({k} to insert)")
        slots = free[:k].astype(np.int32)
        ids = np.arange(self._next_id, self._next_id + k, dtype=np.int32)
        self._next_id += k
        d = self.device

        def arr(a, dtype):
            return wp.array(np.ascontiguousarray(a), dtype=dtype, device=d)

        wp.launch(
            kp.scatter_particles,
            dim=k,
            inputs=[
                arr(slots, int),
                arr(position, wp.vec3),
                arr(np.asarray(velocity, np.float32).reshape(k, 3), wp.vec3),
                arr(np.asarray(angular_velocity, np.float32).reshape(k, 3), wp.vec3),
                arr(radius, float),
                arr(material, int),
                arr(ids, int),
                arr(np.zeros(k) if liquid is None else np.asarray(liquid).reshape(k), float),
                self._density,
                self.x[0],
                self.v[0],
                self.w[0],
                self.particles.radius,
                self.particles.mass,
                self.particles.inertia,
                self.particles.material,
                self.ids,
                self.particles.flags,
                self.particles.liquid,
                self.bridges[0],
                self.contacts.wall_slot_wall,
                self.contacts.last_wall,
                self.contacts.neighbour_count,
                self.contacts.wall_candidate_count,
            ],
            device=d,
        )
        self.request_rebuild()
        return ids.astype(np.int64)

    def remove_particles(self, slots) -> None:
        """Free the given particle slots."""
        slots = np.asarray(slots, dtype=np.int32).reshape(-1)
        if len(slots):
            wp.launch(
                kp.deactivate,
                dim=len(slots),
                inputs=[wp.array(slots, dtype=int, device=self.device), self.particles.flags],
                device=self.device,
            )

    def request_rebuild(self) -> None:
        self._rebuild_flag.fill_(1)

    # ----------------------------------------------------------------------------- neighbours
    def _compute_order(self) -> None:
        n = self.capacity
        wp.launch(
            kn.cell_keys,
            dim=n,
            inputs=[
                self.x[0],
                self.particles.flags,
                self._grid_origin,
                1.0 / self.cell_size,
                self._table_mask,
                self._keys,
                self._order,
                self._cells,
            ],
            device=self.device,
        )
        wp.utils.radix_sort_pairs(self._keys, self._order, n)

    def _rebuild(self) -> None:
        """Rebuild cell list, neighbour lists (carrying history) and wall candidates."""
        c, p = self.contacts, self._prev
        wp.copy(p["count"], c.neighbour_count)
        for key, src in (
            ("neighbour", c.neighbour),
            ("touching", c.touching),
            ("spring_t", c.spring_t),
            ("spring_r", c.spring_r),
        ):
            _copy_entries(p[key], src)
        self._build_lists()

    def _build_lists(self) -> None:
        """Build lists from positions, carrying history from ``_prev`` (rows ``_row_of``)."""
        n, c, p = self.capacity, self.contacts, self._prev
        self._compute_order()
        self._cell_start.zero_()
        self._cell_end.zero_()
        wp.launch(
            kn.cell_ranges,
            dim=n,
            inputs=[self._keys, n, self._table_mask, self._cell_start, self._cell_end],
            device=self.device,
        )
        wp.launch(
            kn.build_neighbour_lists,
            dim=n,
            inputs=[
                self.x[0],
                self.particles.radius,
                self.particles.flags,
                self._cells,
                self._order,
                self._cell_start,
                self._cell_end,
                self._table_mask,
                self.options.skin,
                int(self.half_lists),
                self._row_of,
                self._id_before_sort,
                self.ids,
                p["neighbour"],
                p["count"],
                p["touching"],
                p["spring_t"],
                p["spring_r"],
                c.neighbour,
                c.neighbour_count,
                c.touching,
                c.spring_t,
                c.spring_r,
                c.position_at_build,
                c.flags,
            ],
            device=self.device,
        )
        if self.model.has_walls:
            self._build_wall_candidates()
        wp.launch(kn.end_rebuild, dim=1, inputs=[c.flags], device=self.device)

    def _build_wall_candidates(self) -> None:
        wp.launch(
            kn.build_wall_candidates,
            dim=self.capacity,
            inputs=[
                self.x[0],
                self.particles.radius,
                self.particles.flags,
                self.model.walls,
                self.params.wall_half_skin,
                self.options.bridge_reach,
                self.contacts,
            ],
            device=self.device,
        )

    def _rebuild_walls(self) -> None:
        """Wall candidates alone (a particle moved half the wall skin), history kept."""
        self._build_wall_candidates()
        wp.launch(kn.end_wall_rebuild, dim=1, inputs=[self.contacts.flags], device=self.device)

    def _rebuild_in_graph(self) -> None:
        """A rebuild captured in a graph: held for the host if the spatial sort is due."""
        flags = self.contacts.flags
        interval = self.options.sort_interval
        wp.launch(kn.hold_if_sort_due, dim=1, inputs=[flags, interval], device=self.device)
        self._rebuild()

    def _sort(self) -> None:
        """Reorder particle slots along the cell hash so neighbours sit close in memory.

        Each array is gathered into scratch and copied back, so every array keeps its place
        and the captured graphs, which hold their addresses, stay valid (the state's double
        buffers only swap, as a step does)."""
        n, d = self.capacity, self.device
        self._compute_order()
        order = self._order[:n]
        for buffers in (self.x, self.v, self.w):
            wp.launch(kn.gather_vec3, dim=n, inputs=[buffers[0], order, buffers[1]], device=d)
            buffers[0], buffers[1] = buffers[1], buffers[0]
        wp.launch(kn.gather_int, dim=n, inputs=[self.bridges[0], order, self.bridges[1]], device=d)
        self.bridges[0], self.bridges[1] = self.bridges[1], self.bridges[0]
        pa = self.particles
        for name, kernel in (
            ("radius", kn.gather_float),
            ("mass", kn.gather_float),
            ("inertia", kn.gather_float),
            ("material", kn.gather_int),
            ("flags", kn.gather_int),
            ("liquid", kn.gather_float),
        ):
            src = getattr(pa, name)
            before = wp.clone(src)
            wp.launch(kernel, dim=n, inputs=[before, order, src], device=d)
        ids_before = wp.clone(self.ids)
        wp.launch(kn.gather_int, dim=n, inputs=[ids_before, order, self.ids], device=d)
        c = self.contacts
        last_wall = wp.clone(c.last_wall)
        wp.launch(kn.gather_int, dim=n, inputs=[last_wall, order, c.last_wall], device=d)
        for name, kernel in (
            ("wall_slot_wall", kn.gather_columns_int),
            ("wall_slot_normal", kn.gather_columns_vec3),
            ("wall_slot_spring_t", kn.gather_columns_vec3),
            ("wall_slot_spring_r", kn.gather_columns_vec3),
            ("wall_slot_state", kn.gather_columns_int),
        ):
            dst = getattr(c, name)
            before = self._entries(dst.shape[0], dst.dtype)
            _copy_entries(before, dst)
            wp.launch(kernel, dim=dst.shape, inputs=[before, order, dst], device=d)
        # The rebuild that follows maps the old rows' history onto the new rows.
        self._row_of = wp.clone(order)
        self._id_before_sort = ids_before
        self._rebuild()
        self._row_of = self._row_identity
        self._id_before_sort = self.ids
        self.contacts.flags[FLAG_REBUILDS_AT_SORT : FLAG_REBUILDS_AT_SORT + 1].fill_(
            self.rebuild_count
        )

    def contact_counts(self) -> np.ndarray:
        """Particle-particle contacts of each slot at the last step (both partners count the
        contact, with half lists and with full ones), shape [capacity]."""
        c = self.contacts
        touching = (c.touching.numpy().T & TOUCH_CONTACT) != 0  # [particle, entry]
        entries = np.minimum(c.neighbour_count.numpy(), touching.shape[1])
        touching &= np.arange(touching.shape[1])[None, :] < entries[:, None]
        counts = touching.sum(axis=1)
        if self.half_lists:  # the partners of each owner's entries
            counts = counts + np.bincount(c.neighbour.numpy().T[touching], minlength=self.capacity)
        return counts

    @property
    def rebuild_count(self) -> int:
        """Neighbour rebuilds so far (read from the device)."""
        return int(self.contacts.flags.numpy()[FLAG_REBUILDS])

    @property
    def wall_rebuild_count(self) -> int:
        """Wall-candidate builds on their own so far (read from the device)."""
        return int(self.contacts.flags.numpy()[FLAG_WALL_REBUILDS])

    def _sort_due(self) -> bool:
        interval = self.options.sort_interval
        f = self.contacts.flags.numpy()
        return bool(interval) and f[FLAG_REBUILDS] - f[FLAG_REBUILDS_AT_SORT] >= interval

    def _maybe_rebuild(self) -> None:
        f = self.contacts.flags.numpy()  # one read of both requests
        if f[FLAG_WALL_REBUILD] != 0 and f[FLAG_REBUILD] == 0 and self.model.has_walls:
            self._rebuild_walls()
            self._grow_if_overflowed()
        if f[FLAG_REBUILD] != 0:
            # The sort rides on a displacement rebuild: it happens at the same step however
            # the steps are batched (the contact sums' order, and so the last bits, follow it).
            if self._sort_due():
                self._sort()
            else:
                self._rebuild()
            self._grow_if_overflowed()

    # ----------------------------------------------------------------------------- stepping
    def _launch_step(self) -> None:
        k, c, n, d = self._kernels, self.contacts, self.capacity, self.device
        state = [self.x[0], self.v[0], self.w[0], self.bridges[0]]
        common = [
            self.params, self.model.pairs, self.particles, *state, c, self.sensors, self.anomalies
        ]  # fmt: skip
        if k.pairs_once is not None:
            wp.launch(k.pairs_once, dim=n, inputs=[*common, *self._pair_sums], device=d)
        if k.pair_entries is not None:
            dim = (c.neighbour.shape[0], n)
            wp.launch(k.pair_entries, dim=dim, inputs=[*common, self.scratch], device=d)
        if k.wall_entries is not None:
            wp.launch(
                k.wall_entries,
                dim=(c.wall_candidate.shape[0], n),
                inputs=[self.particles, self.model.walls, self.x[0], c, self.scratch],
                device=d,
            )
        wp.launch(
            k.step,
            dim=self.capacity,
            inputs=[
                self.params,
                self.model.pairs,
                self.particles,
                self.model.walls,
                self.x[0],
                self.v[0],
                self.w[0],
                self.bridges[0],
                self.contacts,
                self.x[1],
                self.v[1],
                self.w[1],
                self.bridges[1],
                self.sensors,
                self.anomalies,
                *self._pair_sums,
                self.scratch,
            ],
            device=self.device,
        )
        for buffers in (self.x, self.v, self.w, self.bridges):
            buffers[0], buffers[1] = buffers[1], buffers[0]

    def _move_walls(self) -> None:
        walls = self.model.walls
        wp.launch(
            kp.move_triangles,
            dim=walls.triangle_count,
            inputs=[
                walls.tri_wall,
                walls.velocity,
                walls.angular_velocity,
                walls.origin,
                self.options.dt,
                walls.tri_a,
                walls.tri_b,
                walls.tri_c,
                walls.tri_normal,
                self.model._mesh.points,
            ],
            device=self.device,
        )
        origin = walls.origin.numpy() + walls.velocity.numpy() * self.options.dt
        walls.origin.assign(origin)
        self.model._mesh.refit()
        # Moving geometry invalidates wall candidates: rebuild every step it moves.
        self.request_rebuild()

    def _remove_outside(self) -> None:
        o = self.options
        wp.launch(
            kp.remove_at_outlets,
            dim=self.capacity,
            inputs=[
                self.x[0],
                self.particles.mass,
                self.particles.flags,
                self.ids,
                self.contacts.last_wall,
                self._outlet_lower,
                self._outlet_upper,
                len(o.outlets),
                wp.vec3(*o.domain_lower),
                wp.vec3(*o.domain_upper),
                self.outlet_mass,
                self.outlet_number,
                self.anomalies,
            ],
            device=self.device,
        )

    def step(self, count: int = 1, use_graph: bool | None = None) -> None:
        """Advance ``count`` steps of ``dt``.

        Args:
            count: number of steps.
            use_graph: capture the batch as a graph (default: when no mesh moves).
        """
        if count <= 0:
            return
        use_graph = (
            self.uses_graphs if use_graph is None else use_graph and not self._graphs_failed
        )
        left = count
        while left > 0:
            skipped = self._step_graph(left) if use_graph else self._plain_steps(left)
            held = self._release_hold() + skipped
            self.step_count += left - held
            left = held
        self.check()

    def _release_hold(self) -> int:
        """After a batch: if its steps held (``FLAG_HOLD``), do what they waited for (grow
        the lists, or sort) and return how many held, to run again."""
        f = self.contacts.flags.numpy()
        hold, held = int(f[FLAG_HOLD]), int(f[FLAG_HELD_STEPS])
        if not hold:
            return 0
        self.contacts.flags[FLAG_HOLD : FLAG_HELD_STEPS + 1].zero_()
        self.holds += 1
        self.held_steps += held
        if hold == HOLD_OVERFLOW:
            self._grow_if_overflowed()
        else:
            self._maybe_rebuild()  # the rebuild request stands, and the sort is due
        return held

    @property
    def uses_graphs(self) -> bool:
        """Whether ``step`` replays graphs by default (no mesh moves, capture works)."""
        return not self._moving_mesh and not self._graphs_failed

    @property
    def time(self) -> float:
        """Simulated time [s]: steps times the time step, so that it does not depend on how
        the steps were batched (a sum of batch durations would, in its last bits)."""
        return self.step_count * self.options.dt

    def _step_graph(self, count: int) -> int:
        """``count`` steps as graphs of power-of-two sizes up to the device's largest (each
        captured once, so a batch cut short by a feeder event reuses the graphs instead of
        capturing anew); an odd last step runs plainly. After a graph whose steps held, the
        rest is left for after the host has acted (the hold flag is read after each graph:
        a sync on CUDA, where ``Twin.step`` syncs once a graph anyway). Returns the steps
        left."""
        if self._graphs and self.x[0] is not self._graph_home:
            # An odd plain step left the state in the other buffer of each pair: the graphs
            # read the buffers they were captured with, so move the state back there.
            for buffers in (self.x, self.v, self.w, self.bridges):
                wp.copy(buffers[1], buffers[0])
                buffers[0], buffers[1] = buffers[1], buffers[0]
        left = count
        while left >= 2:
            size = min(1 << (left.bit_length() - 1), self._graph_steps)
            graph = self._graphs.get(size) or self._capture(size)
            if graph is None:  # capture unsupported: the rest runs plainly
                return self._plain_steps(left)
            wp.capture_launch(graph)
            left -= size
            if self._holding():
                return left  # the host acts before any more steps
        return self._plain_steps(left)

    def _holding(self) -> bool:
        return bool(self.contacts.flags.numpy()[FLAG_HOLD])

    def _plain_steps(self, count: int) -> int:
        for _ in range(count):
            self._maybe_rebuild()
            self._launch_step()
            if self._moving_mesh:
                self._move_walls()
            self._remove_outside()
        return 0

    def _capture(self, size: int):
        """Capture ``size`` (even) steps as a graph; None if this build cannot capture."""
        self._maybe_rebuild()
        # Sort once outside the capture so the radix sort's scratch memory already exists
        # at full size: memory allocated while capturing would be baked into the graph.
        self._compute_order()
        try:
            with wp.ScopedCapture(device=self.device) as capture:
                for _ in range(size):
                    wp.capture_if(self._rebuild_flag, on_true=self._rebuild_in_graph)
                    if self.model.has_walls:  # a full rebuild above cleared this one
                        wp.capture_if(self._wall_rebuild_flag, on_true=self._rebuild_walls)
                    self._launch_step()
                    self._remove_outside()
        except Exception as exc:  # capture is unsupported by this driver or build
            log.warning("graph capture failed (%s); stepping without graphs", exc)
            self._graphs_failed = True
            return None
        self._graphs[size] = capture.graph
        self._graph_home = self.x[0]
        return capture.graph  # capturing recorded the launches without running them

    # ----------------------------------------------------------------------------- checks
    def flags(self) -> dict:
        """Device-side counters (overflows, faults) as a dict of ints."""
        f = self.contacts.flags.numpy()
        return {
            "neighbour_overflow": int(f[FLAG_NEIGHBOUR_OVERFLOW]),
            "wall_candidate_overflow": int(f[FLAG_WALL_CANDIDATE_OVERFLOW]),
            "faults": int(f[FLAG_FAULT_COUNT]),
        }

    def _grow_if_overflowed(self) -> None:
        """After a build that overflowed a list, grow the buffers to fit and rebuild."""
        f = self.flags()
        if f["neighbour_overflow"] or f["wall_candidate_overflow"]:
            self.overflow_events += 1
            m = max(self.contacts.neighbour.shape[0], int(1.25 * f["neighbour_overflow"]) + 1)
            q = max(
                self.contacts.wall_candidate.shape[0],
                int(1.25 * f["wall_candidate_overflow"]) + 1,
            )
            self._grow_contacts(m, q)

    def check(self) -> None:
        """Grow overflowing contact buffers; report non-finite particles.

        A neighbour or wall-candidate overflow means a build dropped entries. Stepping without
        a graph grows the lists after every build that overflowed; inside a graph the steps
        after it hold their state until the host has grown them (``FLAG_HOLD``). So no step
        runs with a truncated list, and ``overflow_events`` counts each growth.
        """
        self._grow_if_overflowed()
        f = self.flags()
        if f["faults"]:
            ids_slots = self.contacts.fault_ids.numpy()[: min(f["faults"], FAULT_ID_CAPACITY)]
            self.remove_particles(ids_slots)
            ids = self.ids.numpy()[ids_slots].tolist()
            self.contacts.flags[FLAG_FAULT_COUNT : FLAG_FAULT_COUNT + 1].zero_()
            raise NonFiniteStateError(
                f"{f['faults']} particle(s) reached a non-finite state at t={self.time:.6g} s "
                f"and were removed; particle ids {ids}",
                ids,
            )

    def _grow_contacts(self, m: int, q: int) -> None:
        """Reallocate neighbour and wall-candidate buffers and rebuild, keeping history."""
        old = self.contacts
        self._allocate_contacts(m, q)
        c, p = self.contacts, self._prev
        counters = old.flags.numpy().copy()  # faults and counts carry over
        counters[[FLAG_NEIGHBOUR_OVERFLOW, FLAG_WALL_CANDIDATE_OVERFLOW, FLAG_HOLD]] = 0
        c.flags.assign(counters)
        c.fault_ids, c.max_overlap_ratio = old.fault_ids, old.max_overlap_ratio
        c.last_wall = old.last_wall
        c.wall_slot_wall, c.wall_slot_normal = old.wall_slot_wall, old.wall_slot_normal
        c.wall_slot_spring_t, c.wall_slot_spring_r = old.wall_slot_spring_t, old.wall_slot_spring_r
        c.wall_slot_state = old.wall_slot_state
        # Old entries become a prefix of the wider history the rebuild reads.
        for key, src in (
            ("neighbour", old.neighbour),
            ("touching", old.touching),
            ("spring_t", old.spring_t),
            ("spring_r", old.spring_r),
        ):
            wide = np.zeros_like(p[key].numpy())
            wide[: src.shape[0], : src.shape[1]] = src.numpy()
            p[key].assign(wide)
        wp.copy(p["count"], old.neighbour_count)
        self._build_lists()
        self._graphs = {}
        f = self.flags()
        if f["neighbour_overflow"] or f["wall_candidate_overflow"]:
            raise ContactOverflowError(f"contact buffers still overflow after growing: {f}")

    # ----------------------------------------------------------------------------- output
    def particle_arrays(self) -> dict[str, np.ndarray]:
        """Host copies of the active particles' state."""
        active = self.particles.flags.numpy() == 1
        return {
            "position": self.x[0].numpy()[active].astype(np.float64),
            "velocity": self.v[0].numpy()[active].astype(np.float64),
            "angular_velocity": self.w[0].numpy()[active].astype(np.float64),
            "radius": self.particles.radius.numpy()[active].astype(np.float64),
            "mass": self.particles.mass.numpy()[active].astype(np.float64),
            "material": self.particles.material.numpy()[active].astype(np.int64),
            "id": self.ids.numpy()[active].astype(np.int64),
        }

    def set_speed_limit(self, speed: float) -> None:
        """Fastest a particle can move in the scene [m/s] (``core.anomalies``; inf: no
        check). A device value, so captured graphs read the new one."""
        self.anomalies.speed_limit.fill_(float(speed))

    def read_anomalies(self) -> AnomalyWindow:
        """The anomalies since the last read (then zeroed; see ``core.anomalies``)."""
        return read_and_reset(self.anomalies)

    def max_overlap_ratio(self, reset: bool = True) -> float:
        """Largest overlap / radius since the last reset."""
        value = float(self.contacts.max_overlap_ratio.numpy()[0])
        if reset:
            self.contacts.max_overlap_ratio.zero_()
        return value
