"""The solver: advances a ``State`` under a ``Model`` and a ``Control``.

Host wrappers only: every kernel lives in a ``kernels_*`` module, and list builds in
``lists.py``. A step launches the step's kernels (``kernels_step``) plus, when some particle
moved more than half the skin since the last build, a neighbour rebuild.
A batch of steps is captured once as a graph, with the rebuild as a conditional node
(``wp.capture_if``), so the host neither launches nor synchronises per step: a CUDA graph on
the GPU, and on the CPU Warp's recorded operation stream, replayed in C++ (which spares the
Python argument packing of every launch: several times faster on small scenes,
BENCHMARKS.md). Graphs hold the addresses of the arrays they were captured with, so each is
kept for the state and control it was captured for.

A solver may step several worlds (``Solver`` of a list of models): independent runs in equal
blocks of one state's slots, each under its own control, in the same launches and graphs.
Each world is built, sorted and grown as it would be alone (``lists.py``), so on the CPU a
world of a batch is the same run alone, bit for bit.
"""

import logging
import math

import numpy as np
import warp as wp

from . import kernels_particles as kp
from .binding import Binding, check_worlds
from .contact_laws import RESTING_STEPS
from .control import Control
from .kernels_step import list_wall_particles, make_step_kernel, scratch_arrays, step_scratch
from .lists import ListBuilder, overflow
from .model import Model
from .options import SolverOptions, launch_setting_errors, step_block_dim, step_layout
from .state import State, array_bytes
from .types import (
    FAULT_ID_CAPACITY,
    FLAG_FAULT_COUNT,
    FLAG_HELD_STEPS,
    FLAG_HOLD,
    FLAG_REBUILD,
    FLAG_WALL_REBUILD,
    HOLD_OVERFLOW,
    TOUCH_CONTACT,
    EntryScratch,
    PairParams,
    StepParams,
)

log = logging.getLogger(__name__)

GRAPH_STEPS = 64
"""Largest graph on CUDA [steps]: longer batches replay it repeatedly."""
CPU_GRAPH_STEPS = 8
"""Largest graph on the CPU [steps]. Recording a step takes milliseconds there and replaying a
graph tens of microseconds, so short graphs pay back sooner (feeder events cut batches, and a
capture follows each growth of the lists)."""


class NonFiniteStateError(RuntimeError):
    """Some particles reached a non-finite state (they were frozen and deactivated)."""

    def __init__(self, message: str, particle_ids: list[int], worlds: list[int]):
        super().__init__(message)
        self.particle_ids = particle_ids
        self.worlds = worlds
        """The world of each particle (ids are each world's own)."""


class Solver:
    """Advances states of ``model`` with ``capacity`` particle slots by ``step``.

    Args:
        model: the static model, or one per world (models that differ in walls, materials
            and sensors, not in contact laws: ``binding.check_worlds``).
        capacity: particle slots of each world of its states.
        options: time step, skins, list sizes and kernel choices (one for every world).
    """

    def __init__(self, model, capacity: int, options: SolverOptions):
        if capacity < 1:
            raise ValueError("particle capacity must be at least 1")
        self.models: list[Model] = list(model) if isinstance(model, (list, tuple)) else [model]
        """The model of each world."""
        check_worlds(self.models)
        model = self.models[0]
        self.worlds = len(self.models)
        self.world_capacity = capacity
        """Particle slots of each world."""
        capacity *= self.worlds
        o = options
        for key, error in launch_setting_errors(o.step_max_registers, o.step_block_dim).items():
            raise ValueError(f"{key} {getattr(o, key)}: {error}")
        if options.bridge_reach > options.skin:
            raise ValueError(
                f"skin {options.skin} m is shorter than the bridge rupture distance "
                f"{options.bridge_reach} m: bridges would break at neighbour rebuilds"
            )
        self.model = model
        self.options = options
        self.capacity = capacity
        """Particle slots of all worlds."""
        self.device = model.device
        self.half_lists, self.split_step, apart = step_layout(
            o, self.device.is_cuda, self.world_capacity
        )
        """Each pair listed and computed once; pair entries and wall candidates in threads of
        their own (``SolverOptions.half_lists``, ``split_step``)."""
        self._kernels = make_step_kernel(
            model.normal_model,
            model.rolling_model,
            model.has_walls,
            model.capillary_model,
            model.grid is not None,
            self.half_lists,
            self.split_step,
            options.step_max_registers,
            apart,
        )
        self.wall_kernel = self._kernels.walls is not None  # (``SolverOptions.wall_kernel``)
        self.step_block_dim = step_block_dim(o.step_block_dim, self.device, capacity)
        """Threads per block of the step kernels (``SolverOptions.step_block_dim``)."""
        self.params = StepParams()
        self.params.dt = options.dt
        self.params.gravity = wp.vec3(*model.spec.gravity)
        self.params.half_skin = 0.5 * options.skin
        self.params.wall_half_skin = 0.5 * (options.wall_skin or options.skin)
        self.params.v_char = model.spec.characteristic_velocity
        g = float(np.linalg.norm(model.spec.gravity))
        self.params.rest_speed = RESTING_STEPS * g * options.dt
        self.params.eta_r = model.spec.rolling_damping
        self.params.tangential_model = model.tangential_model
        self.params.surface_tension = model.spec.surface_tension
        self.params.contact_angle = model.spec.contact_angle
        self.params.bridge_reach = options.bridge_reach
        self.params.crease_cos = math.cos(math.radians(options.crease_angle))
        self.params.overlap_limit = options.overlap_limit
        self.lists = ListBuilder(
            model,
            capacity,
            self.worlds,
            2.0 * options.max_radius + options.skin,
            options.skin,
            self.params.wall_half_skin,
            options.bridge_reach,
            self.half_lists,
            options.sort_interval,
        )
        """Neighbour and wall-candidate list builds (``lists.py``)."""
        n = capacity if self.half_lists else 1
        self._pair_sums = tuple(self._zeros(n, t) for t in (wp.vec3, wp.vec3, int))
        """Half lists: force, torque and bridges of each particle's pairs, summed by the pair
        kernel and cleared by the step kernel."""
        self._scratch: EntryScratch | None = None
        self._density = [
            wp.array(m.material_density, dtype=float, device=self.device) for m in self.models
        ]
        self._pairs = wp.array([m.pairs for m in self.models], PairParams, device=self.device)
        """Per world: the material pairs' contact parameters."""
        self._outlet_lower, self._outlet_upper = self._outlet_boxes()
        self._bindings: dict[tuple, Binding] = {}
        self._graphs_failed = False
        self.graph_steps = GRAPH_STEPS if self.device.is_cuda else CPU_GRAPH_STEPS
        """Largest graph [steps]: longer batches replay it repeatedly."""

    # ----------------------------------------------------------------------------- objects
    def state(self) -> State:
        """A new, empty state for this solver's model and capacity."""
        o = self.options
        return State(
            self.models,
            self.world_capacity,
            o.neighbour_capacity,
            o.wall_candidate_capacity,
            len(o.outlets),
            o.entry_major,
        )

    def control(self, moisture=(), feed_rate: dict | None = None, world: int = 0) -> Control:
        """A control at the initial wall speeds of ``world``'s model."""
        return Control(self.models[world], moisture, feed_rate)

    def forget(self, state: State) -> None:
        """Drop the graphs captured for ``state`` (a state no longer stepped)."""
        self._bindings = {k: b for k, b in self._bindings.items() if b.state is not state}

    def graphs_captured(self, state: State) -> int:
        """Graphs held for ``state`` (with any control)."""
        return sum(len(b.graphs) for b in self._bindings.values() if b.state is state)

    def time(self, state: State) -> float:
        """Simulated time of ``state`` [s]: its steps times the time step, so that it does not
        depend on how the steps were batched (a sum of batch durations would, in its last
        bits)."""
        return state.step_count * self.options.dt

    def _zeros(self, shape, dtype) -> wp.array:
        return wp.zeros(shape, dtype=dtype, device=self.device)

    def _outlet_boxes(self) -> tuple[wp.array, wp.array]:
        boxes = self.options.outlets
        lower = np.array([b[0] for b in boxes] or [(0, 0, 0)], dtype=np.float32)
        upper = np.array([b[1] for b in boxes] or [(0, 0, 0)], dtype=np.float32)
        return tuple(wp.array(a, dtype=wp.vec3, device=self.device) for a in (lower, upper))

    def _binding(self, state: State, control) -> Binding:
        controls = list(control) if isinstance(control, (list, tuple)) else [control]
        if len(controls) != self.worlds or len(state.models) != self.worlds:
            raise ValueError(f"the solver steps {self.worlds} worlds: a state and a control each")
        for k, m in enumerate(self.models):
            if state.models[k] is not m or controls[k].model is not m:
                raise ValueError(f"world {k}: the state and the control must be of its model")
        if state.capacity != self.capacity:
            raise ValueError(f"state of {state.capacity} slots, solver of {self.capacity}")
        key = (id(state), *map(id, controls))
        b = self._bindings.get(key)
        stale = b is None or b.state is not state
        if stale or any(a is not c for a, c in zip(b.controls, controls, strict=True)):
            b = self._bindings[key] = Binding(state, controls)
        if b.contacts is not state.contacts:  # the lists grew: new arrays
            b.graphs, b.home, b.contacts = {}, None, state.contacts
        return b

    def _entry_scratch(self, state: State) -> EntryScratch:
        """The step kernels' scratch (``step_scratch``), shaped for ``state``'s lists."""
        self._scratch = step_scratch(self._scratch, state, self._kernels)
        return self._scratch

    # ----------------------------------------------------------------------------- particles
    def add_particles(
        self,
        state: State,
        position,
        velocity,
        angular_velocity,
        radius,
        material,
        liquid=None,
        world: int = 0,
    ) -> np.ndarray:
        """Insert particles into free slots of ``world`` of ``state``; returns their ids
        (each world numbers its own).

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
        if np.any(material < 0) or np.any(material >= self.models[world].material_count):
            raise ValueError("particle material index out of range")
        free = state.free_slots(world)
        if len(free) < k:
            raise RuntimeError(
                f"particle capacity {state.world_capacity} exhausted ({k} to insert)"
            )
        slots = free[:k].astype(np.int32)
        first = state.next_id[world]
        ids = np.arange(first, first + k, dtype=np.int32)
        state.next_id[world] += k
        d = self.device

        def arr(a, dtype):
            return wp.array(np.ascontiguousarray(a), dtype=dtype, device=d)

        p, c = state.particles, state.contacts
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
                self._density[world],
                state.x[0],
                state.v[0],
                state.w[0],
                p,
                state.bridges[0],
                c,
            ],
            device=d,
        )
        self.lists.request_rebuild(state, world)
        return ids.astype(np.int64)

    def remove_particles(self, state: State, slots) -> None:
        """Free the given particle slots of ``state``."""
        slots = np.asarray(slots, dtype=np.int32).reshape(-1)
        if len(slots):
            wp.launch(
                kp.deactivate,
                dim=len(slots),
                inputs=[wp.array(slots, dtype=int, device=self.device), state.particles.flags],
                device=self.device,
            )

    def contact_counts(self, state: State) -> np.ndarray:
        """Particle-particle contacts of each slot at the last step (both partners count the
        contact, with half lists and with full ones), shape [capacity]."""
        c = state.contacts
        touching = (c.touching.numpy().T & TOUCH_CONTACT) != 0  # [particle, entry]
        entries = np.minimum(c.neighbour_count.numpy(), touching.shape[1])
        touching &= np.arange(touching.shape[1])[None, :] < entries[:, None]
        counts = touching.sum(axis=1)
        if self.half_lists:  # the partners of each owner's entries
            counts = counts + np.bincount(c.neighbour.numpy().T[touching], minlength=self.capacity)
        return counts

    # ----------------------------------------------------------------------------- stepping
    def step(
        self,
        state_in: State,
        state_out: State,
        control: Control,
        count: int = 1,
        use_graph: bool | None = None,
    ) -> None:
        """Advance ``count`` steps of ``dt`` from ``state_in`` into ``state_out`` under
        ``control``. The two may be one state (advanced in place, the usual way); when they
        are two, ``state_in`` is left as it was.

        Args:
            count: number of steps.
            use_graph: capture the batch as a graph (default: when no mesh moves).

        Raises:
            NonFiniteStateError: some particles reached a non-finite state; they were
                removed, and ``state_out`` is otherwise advanced.
        """
        if state_out is not state_in:
            state_out.assign(state_in)
        state = state_out
        if count <= 0:
            return
        use_graph = self.uses_graphs if use_graph is None else use_graph
        use_graph = use_graph and not self._graphs_failed
        left = count
        while left > 0:
            b = self._binding(state, control)
            skipped = self._step_graph(b, left) if use_graph else self._plain_steps(b, left)
            held = self._release_hold(state) + skipped
            state.step_count += left - held
            left = held
        self.check(state)

    @property
    def uses_graphs(self) -> bool:
        """Whether ``step`` replays graphs by default (no mesh moves, capture works)."""
        return self.options.graphs and not self.model.moving_mesh and not self._graphs_failed

    def step_kernels(self, state: State, control: Control) -> None:
        """One step's force and integration kernels alone: no list build, no outlets, no
        checks (for timing them; ``step`` is the way to advance a run)."""
        self._launch_step(self._binding(state, control))
        state.step_count += 1

    def device_bytes(self, state: State) -> int:
        """Bytes of device memory ``state`` and this solver's scratch for it hold."""
        scratch = self._entry_scratch(state)
        own = [*self._pair_sums, *self._density, *scratch_arrays(scratch)]
        return state.device_bytes() + self.lists.device_bytes() + array_bytes(own)

    def _launch_step(self, b: Binding) -> None:
        k, s, d = self._kernels, b.state, self.device
        c, n, block = s.contacts, self.capacity, self.step_block_dim
        motion = [s.x[0], s.v[0], s.w[0], s.bridges[0]]
        common = [self.params, self._pairs, s.particles, *motion, c, b.sensors, b.anomalies]
        if k.pairs_once is not None:
            inputs = [*common, *self._pair_sums]
            wp.launch(k.pairs_once, dim=n, inputs=inputs, device=d, block_dim=block)
        scratch = self._entry_scratch(s)
        if k.pair_entries is not None:
            dim = (c.neighbour.shape[0], n)
            inputs = [*common, scratch]
            wp.launch(k.pair_entries, dim=dim, inputs=inputs, device=d, block_dim=block)
        if k.wall_entries is not None:
            dim, inputs = (c.wall_candidate.shape[0], n), [s.particles, b.walls, s.x[0], c]
            wp.launch(k.wall_entries, dim, [*inputs, scratch], device=d, block_dim=block)
        if k.walls is not None:  # over the particles it lists (those with wall candidates)
            scratch.wall_particle_count.zero_()
            wp.launch(list_wall_particles, dim=n, inputs=[s.particles, c, scratch], device=d)
            inputs = [self.params, self._pairs, s.particles, b.walls, *motion, c, b.sensors]
            inputs += [b.anomalies, scratch]
            wp.launch(k.walls, dim=n, inputs=inputs, device=d, block_dim=block)
        if k.wall_sensing is not None:  # what the wall kernel kept of its contacts
            inputs = [self.params.dt, self._pairs, s.particles, b.walls, self.world_capacity]
            inputs += [b.sensors, b.anomalies, scratch]
            wp.launch(k.wall_sensing, dim=n, inputs=inputs, device=d, block_dim=block)
        wp.launch(
            k.step,
            dim=n,
            inputs=[
                self.params,
                self._pairs,
                s.particles,
                b.walls,
                *motion,
                c,
                s.x[1],
                s.v[1],
                s.w[1],
                s.bridges[1],
                b.sensors,
                b.anomalies,
                *self._pair_sums,
                scratch,
            ],
            device=d,
            block_dim=block,
        )
        for buffers in (s.x, s.v, s.w, s.bridges):
            buffers[0], buffers[1] = buffers[1], buffers[0]

    def _move_walls(self, b: Binding) -> None:
        pose, control = b.state.wall_pose, b.controls[0]  # one world (State)
        walls = pose.walls
        wp.launch(
            kp.move_triangles,
            dim=walls.triangle_count,
            inputs=[
                walls.tri_wall,
                control.velocity,
                control.angular_velocity,
                walls.origin,
                self.options.dt,
                walls.tri_a,
                walls.tri_b,
                walls.tri_c,
                walls.tri_normal,
                pose.points,
            ],
            device=self.device,
        )
        origin = walls.origin.numpy() + control.velocity.numpy() * self.options.dt
        walls.origin.assign(origin)
        pose.mesh.refit()
        # Moving geometry invalidates wall candidates: rebuild every step it moves.
        self.lists.request_rebuild(b.state)

    def _remove_outside(self, b: Binding) -> None:
        o, s = self.options, b.state
        wp.launch(
            kp.remove_at_outlets,
            dim=self.capacity,
            inputs=[
                s.x[0],
                s.particles.mass,
                s.particles.flags,
                s.particles.id,
                s.contacts.last_wall,
                self._outlet_lower,
                self._outlet_upper,
                len(o.outlets),
                wp.vec3(*o.domain_lower),
                wp.vec3(*o.domain_upper),
                self.world_capacity,
                s.outlet_mass,
                s.outlet_number,
                b.anomalies,
            ],
            device=self.device,
        )

    def _release_hold(self, state: State) -> int:
        """After a batch: if its steps held (``FLAG_HOLD``), do what they waited for (grow
        the lists, or sort) and return how many held, to run again."""
        flags = state.contacts.flags
        f = flags.numpy()
        hold, held = int(f[FLAG_HOLD]), int(f[FLAG_HELD_STEPS])
        if not hold:
            return 0
        flags[FLAG_HOLD : FLAG_HELD_STEPS + 1].zero_()
        state.holds += 1
        state.held_steps += held
        if hold == HOLD_OVERFLOW:
            self.lists.grow_if_overflowed(state)
        else:
            self.lists.maybe_rebuild(state)  # the rebuild request stands, and the sort is due
        return held

    def _step_graph(self, b: Binding, count: int) -> int:
        """``count`` steps as graphs of power-of-two sizes up to the device's largest (each
        captured once, so a batch cut short by a feeder event reuses the graphs instead of
        capturing anew); an odd last step runs plainly. After a graph whose steps held, the
        rest is left for after the host has acted (the hold flag is read after each graph:
        a sync on CUDA, where ``Twin.step`` syncs once a graph anyway). Returns the steps
        left."""
        s = b.state
        if b.graphs and s.x[0] is not b.home:
            # An odd plain step left the state in the other buffer of each pair: the graphs
            # read the buffers they were captured with, so move the state back there.
            for buffers in (s.x, s.v, s.w, s.bridges):
                wp.copy(buffers[1], buffers[0])
                buffers[0], buffers[1] = buffers[1], buffers[0]
        left = count
        while left >= 2:
            size = min(1 << (left.bit_length() - 1), self.graph_steps)
            graph = b.graphs.get(size) or self._capture(b, size)
            if graph is None:  # capture unsupported: the rest runs plainly
                return self._plain_steps(b, left)
            wp.capture_launch(graph)
            left -= size
            if s.contacts.flags.numpy()[FLAG_HOLD]:
                return left  # the host acts before any more steps
        return self._plain_steps(b, left)

    def _plain_steps(self, b: Binding, count: int) -> int:
        for _ in range(count):
            self.lists.maybe_rebuild(b.state)
            b = self._binding(b.state, b.controls)  # a growth made new lists
            self._launch_step(b)
            if b.state.wall_pose is not None:
                self._move_walls(b)
            self._remove_outside(b)
        return 0

    def _capture(self, b: Binding, size: int):
        """Capture ``size`` (even) steps as a graph; None if this build cannot capture."""
        s, lists = b.state, self.lists
        lists.maybe_rebuild(s)
        b = self._binding(s, b.controls)
        # Sort once outside the capture so the radix sort's scratch memory already exists
        # at full size: memory allocated while capturing would be baked into the graph.
        lists.compute_order(s)
        self._entry_scratch(s)
        flags = s.contacts.flags
        rebuild = flags[FLAG_REBUILD : FLAG_REBUILD + 1]
        wall_rebuild = flags[FLAG_WALL_REBUILD : FLAG_WALL_REBUILD + 1]
        try:
            with wp.ScopedCapture(device=self.device) as capture:
                for _ in range(size):
                    wp.capture_if(rebuild, on_true=lambda: lists.rebuild_in_graph(s))
                    if self.model.has_walls:  # a full rebuild above cleared this one
                        wp.capture_if(wall_rebuild, on_true=lambda: lists.rebuild_walls(s))
                    self._launch_step(b)
                    self._remove_outside(b)
        except Exception as exc:  # capture is unsupported by this driver or build
            log.warning("graph capture failed (%s); stepping without graphs", exc)
            self._graphs_failed = True
            return None
        b.graphs[size] = capture.graph
        b.home = s.x[0]
        return capture.graph  # capturing recorded the launches without running them

    # ----------------------------------------------------------------------------- checks
    def check(self, state: State) -> None:
        """Grow overflowing contact buffers; report non-finite particles.

        A neighbour or wall-candidate overflow means a build dropped entries. Stepping without
        a graph grows the lists after every build that overflowed; inside a graph the steps
        after it hold their state until the host has grown them (``FLAG_HOLD``). So no step
        runs with a truncated list, and ``State.overflow_events`` counts each growth.
        """
        self.lists.grow_if_overflowed(state)
        f = overflow(state.contacts)
        if f["faults"]:
            ids_slots = state.contacts.fault_ids.numpy()[: min(f["faults"], FAULT_ID_CAPACITY)]
            self.remove_particles(state, ids_slots)
            ids = state.particles.id.numpy()[ids_slots].tolist()
            worlds = (ids_slots // self.world_capacity).tolist()
            flags = state.contacts.flags
            flags[FLAG_FAULT_COUNT : FLAG_FAULT_COUNT + 1].zero_()
            where = f" (worlds {sorted(set(worlds))})" if self.worlds > 1 else ""
            raise NonFiniteStateError(
                f"{f['faults']} particle(s) reached a non-finite state at "
                f"t={self.time(state):.6g} s and were removed; particle ids {ids}{where}",
                ids,
                worlds,
            )
