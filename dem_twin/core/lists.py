"""Contact-list builds: the cell grid, neighbour lists with their history, wall candidates,
the spatial sort, and growing the lists when a build overflows them.

A ``ListBuilder`` owns the scratch a build needs (cell keys and ranges, the history as it was
before the build) and works on whichever ``State`` it is given; the solver calls it when a
step requests a rebuild.
"""

import numpy as np
import warp as wp

from . import kernels_neighbors as kn
from .model import ROLLING_C, Model
from .state import State, array_bytes, copy_entries
from .types import (
    FLAG_FAULT_COUNT,
    FLAG_HOLD,
    FLAG_NEIGHBOUR_OVERFLOW,
    FLAG_REBUILD,
    FLAG_REBUILDS,
    FLAG_REBUILDS_AT_SORT,
    FLAG_WALL_CANDIDATE_OVERFLOW,
    FLAG_WALL_REBUILD,
    Contacts,
)

HISTORY_FIELDS = ("neighbour", "touching", "spring_t", "spring_r")
"""Per-entry arrays a neighbour build carries from the old lists to the new."""
WALL_SLOT_FIELDS = (
    "wall_slot_wall", "wall_slot_normal", "wall_slot_spring_t", "wall_slot_spring_r",
    "wall_slot_state",
)  # fmt: skip
"""Wall-contact history: kept through neighbour builds and list growth, gathered by sorts."""


class ContactOverflowError(RuntimeError):
    """A fixed-capacity contact buffer overflowed and could not be grown."""


def overflow(contacts: Contacts) -> dict:
    """Device-side counters (overflows, faults) as a dict of ints."""
    f = contacts.flags.numpy()
    return {
        "neighbour_overflow": int(f[FLAG_NEIGHBOUR_OVERFLOW]),
        "wall_candidate_overflow": int(f[FLAG_WALL_CANDIDATE_OVERFLOW]),
        "faults": int(f[FLAG_FAULT_COUNT]),
    }


class ListBuilder:
    """Builds the contact lists of states of one model and capacity.

    Args:
        model: the model (walls to list).
        capacity: particle slots of the states it builds for.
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
        self.cell_size = cell_size
        self.skin = skin
        self.wall_half_skin = wall_half_skin
        self.bridge_reach = bridge_reach
        self.half_lists = half_lists
        self.sort_interval = sort_interval
        n = capacity
        table = 1
        while table < 2 * n:
            table *= 2
        self.table_mask = table - 1
        self._grid_origin = wp.vec3(0.0, 0.0, 0.0)
        self._keys = self._zeros(2 * n, int)
        self._order = self._zeros(2 * n, int)
        self._cells = self._zeros(n, wp.vec3i)
        self._cell_start = self._zeros(table, int)
        self._cell_end = self._zeros(table, int)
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
        return array_bytes([*grid, self._row_identity, *self._prev.values()])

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
                self._keys,
                self._order,
                self._cells,
            ],
            device=self.device,
        )
        wp.utils.radix_sort_pairs(self._keys, self._order, n)

    def rebuild(self, state: State, row_of=None, id_before=None) -> None:
        """Rebuild the cell list, the neighbour lists (carrying history) and the wall
        candidates of ``state``."""
        c, p = state.contacts, self._history_for(state)
        wp.copy(p["count"], c.neighbour_count)
        for key in HISTORY_FIELDS:
            copy_entries(p[key], getattr(c, key))
        self._build(state, row_of, id_before)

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
            self._build_wall_candidates(state)
        wp.launch(kn.end_rebuild, dim=1, inputs=[c.flags], device=self.device)

    def _build_wall_candidates(self, state: State) -> None:
        wp.launch(
            kn.build_wall_candidates,
            dim=self.capacity,
            inputs=[
                state.x[0],
                state.particles.radius,
                state.particles.flags,
                state.wall_pose.walls if state.wall_pose is not None else self.model.walls,
                self.wall_half_skin,
                self.bridge_reach,
                state.contacts,
            ],
            device=self.device,
        )

    def rebuild_walls(self, state: State) -> None:
        """Wall candidates alone (a particle moved half the wall skin), history kept."""
        self._build_wall_candidates(state)
        wp.launch(kn.end_wall_rebuild, dim=1, inputs=[state.contacts.flags], device=self.device)

    def rebuild_in_graph(self, state: State) -> None:
        """A rebuild captured in a graph: held for the host if the spatial sort is due."""
        flags = state.contacts.flags
        wp.launch(
            kn.hold_if_sort_due, dim=1, inputs=[flags, self.sort_interval], device=self.device
        )
        self.rebuild(state)

    def sort_due(self, state: State) -> bool:
        f = state.contacts.flags.numpy()
        interval = self.sort_interval
        return bool(interval) and f[FLAG_REBUILDS] - f[FLAG_REBUILDS_AT_SORT] >= interval

    def maybe_rebuild(self, state: State) -> None:
        """Do the builds the last step requested (walls alone, or everything, with the
        spatial sort when it is due)."""
        f = state.contacts.flags.numpy()  # one read of both requests
        if f[FLAG_WALL_REBUILD] != 0 and f[FLAG_REBUILD] == 0 and self.model.has_walls:
            self.rebuild_walls(state)
            self.grow_if_overflowed(state)
        if f[FLAG_REBUILD] != 0:
            # The sort rides on a displacement rebuild: it happens at the same step however
            # the steps are batched (the contact sums' order, and so the last bits, follow it).
            if self.sort_due(state):
                self.sort(state)
            else:
                self.rebuild(state)
            self.grow_if_overflowed(state)

    def sort(self, state: State) -> None:
        """Reorder particle slots along the cell hash so neighbours sit close in memory.

        Each array is gathered into scratch and copied back, so every array keeps its place
        and the captured graphs, which hold their addresses, stay valid (the double buffers
        only swap, as a step does)."""
        n, d = self.capacity, self.device
        self.compute_order(state)
        order = self._order[:n]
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
        rebuilds = int(c.flags.numpy()[FLAG_REBUILDS])
        c.flags[FLAG_REBUILDS_AT_SORT : FLAG_REBUILDS_AT_SORT + 1].fill_(rebuilds)

    # ----------------------------------------------------------------------------- growth
    def grow_if_overflowed(self, state: State) -> bool:
        """After a build that overflowed a list, grow the lists to fit and rebuild; True when
        they grew (graphs captured with the old lists are then stale)."""
        f = overflow(state.contacts)
        if not (f["neighbour_overflow"] or f["wall_candidate_overflow"]):
            return False
        state.overflow_events += 1
        m = max(state.neighbour_capacity, int(1.25 * f["neighbour_overflow"]) + 1)
        q = max(state.wall_candidate_capacity, int(1.25 * f["wall_candidate_overflow"]) + 1)
        self.grow(state, m, q)
        return True

    def grow(self, state: State, m: int, q: int) -> None:
        """Reallocate the neighbour and wall-candidate lists of ``state`` and rebuild them,
        keeping their history."""
        old = state.contacts
        state.contacts = c = state.allocate_contacts(m, q)
        p = self._history_for(state)
        counters = old.flags.numpy().copy()  # faults and counts carry over
        counters[[FLAG_NEIGHBOUR_OVERFLOW, FLAG_WALL_CANDIDATE_OVERFLOW, FLAG_HOLD]] = 0
        c.flags.assign(counters)
        c.fault_ids, c.max_overlap_ratio = old.fault_ids, old.max_overlap_ratio
        c.last_wall = old.last_wall
        for name in WALL_SLOT_FIELDS:
            setattr(c, name, getattr(old, name))
        # Old entries become a prefix of the wider history the build reads.
        for key in HISTORY_FIELDS:
            src = getattr(old, key)
            wide = np.zeros_like(p[key].numpy())
            wide[: src.shape[0], : src.shape[1]] = src.numpy()
            p[key].assign(wide)
        wp.copy(p["count"], old.neighbour_count)
        self._build(state)
        f = overflow(state.contacts)
        if f["neighbour_overflow"] or f["wall_candidate_overflow"]:
            raise ContactOverflowError(f"contact buffers still overflow after growing: {f}")

    def request_rebuild(self, state: State) -> None:
        """Have the next step rebuild the lists (after particles were inserted or moved)."""
        state.contacts.flags[FLAG_REBUILD : FLAG_REBUILD + 1].fill_(1)
