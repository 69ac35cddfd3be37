"""Contact-list builds: the cell grid, neighbour lists with their history, wall candidates,
the spatial sort, and growing the lists when a build overflows them.

A ``ListBuilder`` owns the scratch a build needs (cell keys and ranges, the history as it was
before the build) and works on whichever ``State`` it is given; the solver calls it when a
step requests a rebuild. A state of several worlds (``State.worlds``) is built world by world
in the same launches: each world's slots hash into a table of their own, and a world is
rebuilt, sorted and grown only when its own particles ask for it, with the list capacity its
own run would have, so that each world's lists are the ones it would have alone.
"""

import numpy as np
import warp as wp

from . import kernels_neighbors as kn
from .model import ROLLING_C, Model
from .state import ENTRY_FIELDS, SLOT_FIELDS, State, array_bytes, copy_entries
from .types import (
    FLAG_COUNT,
    FLAG_FAULT_COUNT,
    FLAG_HOLD,
    FLAG_NEIGHBOUR_CAPACITY,
    FLAG_NEIGHBOUR_OVERFLOW,
    FLAG_REBUILD,
    FLAG_REBUILDS,
    FLAG_REBUILDS_AT_SORT,
    FLAG_WALL_CANDIDATE_CAPACITY,
    FLAG_WALL_CANDIDATE_OVERFLOW,
    FLAG_WALL_REBUILD,
    Contacts,
)

HISTORY_FIELDS = ("neighbour", "touching", "spring_t", "spring_r")
"""Per-entry arrays a neighbour build carries from the old lists to the new."""


class ContactOverflowError(RuntimeError):
    """A fixed-capacity contact buffer overflowed and could not be grown."""


def overflow(contacts: Contacts) -> dict:
    """Device-side counters (overflows in any world, faults) as a dict of ints."""
    f = contacts.flags.numpy()
    return {
        "neighbour_overflow": int(f[FLAG_NEIGHBOUR_OVERFLOW]),
        "wall_candidate_overflow": int(f[FLAG_WALL_CANDIDATE_OVERFLOW]),
        "faults": int(f[FLAG_FAULT_COUNT]),
    }


def world_rows(flags: np.ndarray) -> np.ndarray:
    """The worlds' rows of a host copy of ``Contacts.flags``, shape [worlds, FLAG_COUNT]."""
    return flags[FLAG_COUNT:].reshape(-1, FLAG_COUNT)


def copy_prefix(dst: wp.array, src: wp.array) -> None:
    """Copy a per-entry array into the leading entries of a wider one (the rest zero)."""
    wide = np.zeros_like(dst.numpy())
    wide[: src.shape[0], : src.shape[1]] = src.numpy()
    dst.assign(wide)


class ListBuilder:
    """Builds the contact lists of states of one model and capacity.

    Args:
        model: the model (walls to list).
        capacity: particle slots of the states it builds for (all worlds').
        worlds: worlds the slots are shared out to, in equal blocks.
        cell_size: edge of the hashed cell grid [m] (two largest radii and the skin).
        skin: pairs closer than r_i + r_j + skin are listed [m].
        wall_half_skin: wall elements within r + twice this are listed [m].
        bridge_reach: largest liquid-bridge rupture distance [m].
        half_lists: list each pair once, by the particle of the lower id.
        sort_interval: spatially sort every this many neighbour builds (0: never).
    """

    def __init__(
        self,
        model: Model,
        capacity: int,
        worlds: int,
        cell_size: float,
        skin: float,
        wall_half_skin: float,
        bridge_reach: float,
        half_lists: bool,
        sort_interval: int,
    ):
        self.model = model
        self.device = model.device
        self.capacity = capacity
        self.worlds = worlds
        self.world_capacity = capacity // worlds
        self.cell_size = cell_size
        self.skin = skin
        self.wall_half_skin = wall_half_skin
        self.bridge_reach = bridge_reach
        self.half_lists = half_lists
        self.sort_interval = sort_interval
        n = capacity
        table = 1
        while table < 2 * self.world_capacity:  # the table a world alone would have
            table *= 2
        self.table_mask = table - 1
        self._grid_origin = wp.vec3(0.0, 0.0, 0.0)
        self._keys = self._zeros(2 * n, int)
        self._order = self._zeros(2 * n, int)
        self._cells = self._zeros(n, wp.vec3i)
        self._cell_start = self._zeros(worlds * (table + 1), int)
        self._cell_end = self._zeros(worlds * (table + 1), int)
        self._history_capacity = self._zeros(worlds, int)
        """Per world: the neighbour capacity the lists were built with before a build."""
        self._grid = kn.CellGrid()
        self._grid.cells, self._grid.order = self._cells, self._order
        self._grid.cell_start, self._grid.cell_end = self._cell_start, self._cell_end
        self._grid.table_mask = self.table_mask
        self._row_identity = wp.array(np.arange(n, dtype=np.int32), dtype=int, device=self.device)
        self._prev: dict[str, wp.array] = {}
        """History as it was before a build (the build reads it to carry springs over)."""

    def _zeros(self, shape, dtype) -> wp.array:
        return wp.zeros(shape, dtype=dtype, device=self.device)

    def device_bytes(self) -> int:
        """Bytes of the build scratch (cell grid, history before a build)."""
        grid = [self._keys, self._order, self._cells, self._cell_start, self._cell_end]
        own = [self._row_identity, self._history_capacity, *self._prev.values()]
        return array_bytes([*grid, *own])

    def _history_for(self, state: State) -> dict[str, wp.array]:
        """The before-build history arrays, shaped for ``state``'s lists."""
        m = state.neighbour_capacity
        p = self._prev
        if not p or p["neighbour"].shape[0] != m or p["count"].shape[0] != state.capacity:
            rolling_c = self.model.rolling_model == ROLLING_C
            spring_r = state.entries(m, wp.vec3) if rolling_c else self._zeros((1, 1), wp.vec3)
            self._prev = p = {
                "neighbour": state.entries(m, int),
                "count": self._zeros(state.capacity, int),
                "touching": state.entries(m, int),
                "spring_t": state.entries(m, wp.vec3),
                "spring_r": spring_r,
            }
        return p

    # ----------------------------------------------------------------------------- builds
    def compute_order(self, state: State) -> None:
        """Cell keys of the slots, and the slots sorted by them."""
        n = self.capacity
        wp.launch(
            kn.cell_keys,
            dim=n,
            inputs=[
                state.x[0],
                state.particles.flags,
                self._grid_origin,
                1.0 / self.cell_size,
                self.table_mask,
                self.world_capacity,
                self._keys,
                self._order,
                self._cells,
            ],
            device=self.device,
        )
        wp.utils.radix_sort_pairs(self._keys, self._order, n)

    def rebuild(self, state: State, row_of=None, id_before=None, keep_capacity=False) -> None:
        """Rebuild the cell list, the neighbour lists (carrying history) and the wall
        candidates of the worlds of ``state`` that asked for it (``FLAG_REBUILD`` in their
        rows). ``keep_capacity``: the history's capacities were set by the caller (a growth,
        which raised the lists' own)."""
        c, p = state.contacts, self._history_for(state)
        wp.copy(p["count"], c.neighbour_count)
        for key in HISTORY_FIELDS:
            copy_entries(p[key], getattr(c, key))
        if not keep_capacity:
            self._note_capacities(state)
        self._build(state, row_of, id_before)

    def _note_capacities(self, state: State) -> None:
        wp.launch(
            kn.world_capacities,
            dim=self.worlds,
            inputs=[state.contacts.flags, self._history_capacity],
            device=self.device,
        )

    def _build(self, state: State, row_of=None, id_before=None) -> None:
        """Build lists from positions, carrying history from the before-build arrays (rows
        ``row_of``: identity unless a sort just moved the slots)."""
        n, c, p = self.capacity, state.contacts, self._history_for(state)
        self.compute_order(state)
        self._cell_start.zero_()
        self._cell_end.zero_()
        wp.launch(
            kn.cell_ranges,
            dim=n,
            inputs=[self._keys, n, self.table_mask, self._cell_start, self._cell_end],
            device=self.device,
        )
        history = kn.History()
        history.capacity = self._history_capacity
        history.row_of = self._row_identity if row_of is None else row_of
        history.id = state.particles.id if id_before is None else id_before
        for name in ("neighbour", "count", "touching", "spring_t", "spring_r"):
            setattr(history, name, p[name])
        wp.launch(
            kn.build_neighbour_lists,
            dim=n,
            inputs=[
                state.x[0],
                state.particles.radius,
                state.particles.flags,
                state.particles.id,
                self._grid,
                self.skin,
                int(self.half_lists),
                history,
                c,
            ],
            device=self.device,
        )
        if self.model.has_walls:
            self._build_wall_candidates(state, kn.BUILD_ALL)
        wp.launch(kn.end_rebuild, dim=1, inputs=[c.flags, self.worlds], device=self.device)

    def _build_wall_candidates(self, state: State, mode) -> None:
        wp.launch(
            kn.build_wall_candidates,
            dim=self.capacity,
            inputs=[
                state.x[0],
                state.particles.radius,
                state.particles.flags,
                state.world_walls(),
                self.wall_half_skin,
                self.bridge_reach,
                mode,
                state.contacts,
            ],
            device=self.device,
        )

    def rebuild_walls(self, state: State) -> None:
        """Wall candidates alone (a particle moved half the wall skin), history kept, in the
        worlds that ask for them alone."""
        self._build_wall_candidates(state, kn.BUILD_WALLS)
        flags = state.contacts.flags
        wp.launch(kn.end_wall_rebuild, dim=1, inputs=[flags, self.worlds], device=self.device)

    def rebuild_in_graph(self, state: State) -> None:
        """A rebuild captured in a graph: held for the host if the spatial sort is due."""
        flags = state.contacts.flags
        inputs = [flags, self.sort_interval, self.worlds]
        wp.launch(kn.hold_if_sort_due, dim=1, inputs=inputs, device=self.device)
        self.rebuild(state)

    def sort_due(self, rows: np.ndarray) -> np.ndarray:
        """Per world (``world_rows``): whether its spatial sort is due."""
        interval = self.sort_interval
        due = rows[:, FLAG_REBUILDS] - rows[:, FLAG_REBUILDS_AT_SORT] >= interval
        return due & bool(interval)

    def maybe_rebuild(self, state: State) -> None:
        """Do the builds the last step requested, each world's own (walls alone, or
        everything, with the spatial sort when it is due)."""
        rows = world_rows(state.contacts.flags.numpy())  # one read of every request
        full = rows[:, FLAG_REBUILD] != 0
        if np.any((rows[:, FLAG_WALL_REBUILD] != 0) & ~full) and self.model.has_walls:
            self.rebuild_walls(state)
            self.grow_if_overflowed(state)
        if np.any(full):
            # The sort rides on a displacement rebuild: it happens at the same step however
            # the steps are batched (the contact sums' order, and so the last bits, follow it).
            due = self.sort_due(rows) & full
            if np.any(due):
                self.sort(state, due)
            else:
                self.rebuild(state)
            self.grow_if_overflowed(state)

    def sort(self, state: State, worlds=None) -> None:
        """Reorder the particle slots of ``worlds`` (a mask; default all) along the cell hash
        so neighbours sit close in memory, and rebuild the worlds that ask for it.

        Each array is gathered into scratch and copied back, so every array keeps its place
        and the captured graphs, which hold their addresses, stay valid (the double buffers
        only swap, as a step does)."""
        n, d = self.capacity, self.device
        worlds = np.ones(self.worlds, bool) if worlds is None else np.asarray(worlds, bool)
        self._request(state, worlds)
        self.compute_order(state)
        order = self._order[:n]
        mask = wp.array(worlds.astype(np.int32), dtype=int, device=d)
        wp.launch(kn.keep_unsorted, dim=n, inputs=[order, mask, self.world_capacity], device=d)
        for buffers in (state.x, state.v, state.w):
            wp.launch(kn.gather_vec3, dim=n, inputs=[buffers[0], order, buffers[1]], device=d)
            buffers[0], buffers[1] = buffers[1], buffers[0]
        bridges = state.bridges
        wp.launch(kn.gather_int, dim=n, inputs=[bridges[0], order, bridges[1]], device=d)
        bridges[0], bridges[1] = bridges[1], bridges[0]
        pa = state.particles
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
        ids_before = wp.clone(pa.id)
        wp.launch(kn.gather_int, dim=n, inputs=[ids_before, order, pa.id], device=d)
        c = state.contacts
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
            before = state.entries(dst.shape[0], dst.dtype)
            copy_entries(before, dst)
            wp.launch(kernel, dim=dst.shape, inputs=[before, order, dst], device=d)
        # The rebuild that follows maps the old rows' history onto the new rows.
        self.rebuild(state, wp.clone(order), ids_before)
        flags = c.flags.numpy()
        rows = world_rows(flags)
        rows[worlds, FLAG_REBUILDS_AT_SORT] = rows[worlds, FLAG_REBUILDS]
        c.flags.assign(flags)

    # ----------------------------------------------------------------------------- growth
    def grow_if_overflowed(self, state: State) -> bool:
        """After a build that overflowed a world's list, grow that world's lists to fit and
        rebuild them; True when the lists were reallocated (graphs captured with the old
        ones are then stale)."""
        f = state.contacts.flags.numpy()
        if not (f[FLAG_NEIGHBOUR_OVERFLOW] or f[FLAG_WALL_CANDIDATE_OVERFLOW]):
            return False
        rows = world_rows(f)
        over = (rows[:, FLAG_NEIGHBOUR_OVERFLOW] > 0) | (rows[:, FLAG_WALL_CANDIDATE_OVERFLOW] > 0)
        state.overflow_events += 1
        for w in np.flatnonzero(over):
            state.world_overflow_events[w] += 1
            r = rows[w]
            m = max(r[FLAG_NEIGHBOUR_CAPACITY], int(1.25 * r[FLAG_NEIGHBOUR_OVERFLOW]) + 1)
            q = max(
                r[FLAG_WALL_CANDIDATE_CAPACITY], int(1.25 * r[FLAG_WALL_CANDIDATE_OVERFLOW]) + 1
            )
            r[FLAG_NEIGHBOUR_CAPACITY], r[FLAG_WALL_CANDIDATE_CAPACITY] = m, q
        return self.grow(
            state, rows[:, FLAG_NEIGHBOUR_CAPACITY], rows[:, FLAG_WALL_CANDIDATE_CAPACITY], over
        )

    def grow(self, state: State, m, q, worlds=None) -> bool:
        """Give the worlds of ``state`` neighbour capacities ``m`` and wall-candidate
        capacities ``q`` (per world, or one for all), widening the lists where a world needs
        it, and rebuild ``worlds`` (a mask; default all) with their history kept; True when
        the lists were reallocated."""
        k = self.worlds
        m = np.broadcast_to(np.asarray(m, dtype=np.int32), (k,))
        q = np.broadcast_to(np.asarray(q, dtype=np.int32), (k,))
        worlds = np.ones(k, bool) if worlds is None else np.asarray(worlds, bool)
        self._note_capacities(state)  # the history's own, before they change
        old = state.contacts
        width = max(int(m.max()), state.neighbour_capacity)
        depth = max(int(q.max()), state.wall_candidate_capacity)
        wider = (width, depth) != (state.neighbour_capacity, state.wall_candidate_capacity)
        if wider:
            state.contacts = c = state.allocate_contacts(width, depth)
            for name in ENTRY_FIELDS:  # old entries become a prefix of the wider lists
                src, dst = getattr(old, name), getattr(c, name)
                if src.shape == dst.shape:
                    copy_entries(dst, src)
                else:
                    copy_prefix(dst, src)
            for name in SLOT_FIELDS:
                copy_entries(getattr(c, name), getattr(old, name))
        flags = state.contacts.flags.numpy()
        flags[[FLAG_NEIGHBOUR_OVERFLOW, FLAG_WALL_CANDIDATE_OVERFLOW, FLAG_HOLD]] = 0
        rows = world_rows(flags)
        rows[:, FLAG_NEIGHBOUR_CAPACITY], rows[:, FLAG_WALL_CANDIDATE_CAPACITY] = m, q
        rows[:, [FLAG_NEIGHBOUR_OVERFLOW, FLAG_WALL_CANDIDATE_OVERFLOW]] = 0
        rows[worlds, FLAG_REBUILD] = 1
        flags[FLAG_REBUILD] = 1
        state.contacts.flags.assign(flags)
        self.rebuild(state, keep_capacity=True)
        f = overflow(state.contacts)
        if f["neighbour_overflow"] or f["wall_candidate_overflow"]:
            raise ContactOverflowError(f"contact buffers still overflow after growing: {f}")
        return wider

    def _request(self, state: State, worlds) -> None:
        """Set the rebuild requests of ``worlds`` (a mask) and the batch's, on the device (no
        read back: a moving mesh asks every step)."""
        flags = state.contacts.flags
        for w in np.flatnonzero(worlds):
            at = int(w + 1) * FLAG_COUNT + FLAG_REBUILD
            flags[at : at + 1].fill_(1)
        flags[FLAG_REBUILD : FLAG_REBUILD + 1].fill_(1)

    def request_rebuild(self, state: State, world: int | None = None) -> None:
        """Have the next step rebuild the lists of ``world`` (default every world), after
        particles were inserted or moved there."""
        mask = np.zeros(self.worlds, bool)
        mask[slice(None) if world is None else world] = True
        self._request(state, mask)
