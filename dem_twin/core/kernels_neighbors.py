"""Kernels of the neighbour search: hashed cell list, Verlet lists with a skin, wall
candidates, history carried over between builds, and spatial sorting."""

import warp as wp

from .geometry import candidate_element
from .types import (
    FLAG_HOLD,
    FLAG_NEIGHBOUR_CAPACITY,
    FLAG_NEIGHBOUR_OVERFLOW,
    FLAG_REBUILD,
    FLAG_REBUILDS,
    FLAG_REBUILDS_AT_SORT,
    FLAG_WALL_CANDIDATE_CAPACITY,
    FLAG_WALL_CANDIDATE_OVERFLOW,
    FLAG_WALL_REBUILD,
    FLAG_WALL_REBUILDS,
    HOLD_OVERFLOW,
    HOLD_SORT,
    PARTICLE_ACTIVE,
    SIDE_MATCH,
    TOUCH_BRIDGE,
    Contacts,
    Walls,
    vec8f,
    world_flag,
)

BUILD_ALL = wp.constant(0)
"""``build_wall_candidates`` in a full build: the worlds that asked for one."""
BUILD_WALLS = wp.constant(1)
"""``build_wall_candidates`` on its own: the worlds that asked for wall candidates alone."""


@wp.func
def cell_of(x: wp.vec3, origin: wp.vec3, inv_cell: float):
    d = (x - origin) * inv_cell
    return wp.vec3i(int(wp.floor(d[0])), int(wp.floor(d[1])), int(wp.floor(d[2])))


@wp.func
def cell_hash(c: wp.vec3i, table_mask: int):
    h = (c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791)
    return h & table_mask


@wp.kernel(enable_backward=False)
def cell_keys(
    x: wp.array(dtype=wp.vec3),
    flags: wp.array(dtype=int),
    origin: wp.vec3,
    inv_cell: float,
    table_mask: int,
    world_capacity: int,
    keys: wp.array(dtype=int),
    order: wp.array(dtype=int),
    cells: wp.array(dtype=wp.vec3i),
):
    """World-major keys: world w's cells hash into keys w * (table + 1) + hash, its free slots
    into the key after them, so the sorted slots of each world stay together and in the order
    its own run sorts them (the sort is stable)."""
    i = wp.tid()
    order[i] = i
    base = (i // world_capacity) * (table_mask + 2)
    if flags[i] != PARTICLE_ACTIVE:
        keys[i] = base + table_mask + 1  # sorts after every real cell of its world
        return
    c = cell_of(x[i], origin, inv_cell)
    cells[i] = c
    keys[i] = base + cell_hash(c, table_mask)


@wp.kernel(enable_backward=False)
def cell_ranges(
    keys: wp.array(dtype=int),
    count: int,
    table_mask: int,
    cell_start: wp.array(dtype=int),
    cell_end: wp.array(dtype=int),
):
    s = wp.tid()
    k = keys[s]
    if k % (table_mask + 2) > table_mask:  # a free slot
        return
    if s == 0 or keys[s - 1] != k:
        cell_start[k] = s
    if s == count - 1 or keys[s + 1] != k:
        cell_end[k] = s + 1


@wp.struct
class CellGrid:
    """The hashed cell list of one build: each slot's cell, the slots sorted by cell key and
    each key's range in that order."""

    cells: wp.array(dtype=wp.vec3i)
    order: wp.array(dtype=int)
    cell_start: wp.array(dtype=int)
    cell_end: wp.array(dtype=int)
    table_mask: int
    """Each world's hash table has table_mask + 1 keys (and one for its free slots)."""


@wp.struct
class History:
    """The lists as they were before a build, indexed by the old rows (``row_of``), with the
    ids the old rows held."""

    capacity: wp.array(dtype=int)
    """Per world: the neighbour capacity the old lists were built with (a world's entries
    beyond it are another world's width, never its own history)."""
    row_of: wp.array(dtype=int)
    id: wp.array(dtype=int)
    neighbour: wp.array2d(dtype=int)
    count: wp.array(dtype=int)
    touching: wp.array2d(dtype=int)
    spring_t: wp.array2d(dtype=wp.vec3)
    spring_r: wp.array2d(dtype=wp.vec3)


@wp.kernel(enable_backward=False)
def build_neighbour_lists(
    x: wp.array(dtype=wp.vec3),
    radius: wp.array(dtype=float),
    flags: wp.array(dtype=int),
    id_new: wp.array(dtype=int),
    grid: CellGrid,
    skin: float,
    half: int,
    old: History,
    contacts: Contacts,
):
    """Verlet lists of every slot (pairs within r_i + r_j + skin), carrying the springs and
    bridges of pairs that were touching from the old lists."""
    cells, order, table_mask = grid.cells, grid.order, grid.table_mask
    cell_start, cell_end = grid.cell_start, grid.cell_end
    row_of, id_old, count_old = old.row_of, old.id, old.count
    neighbour_old, touching_old = old.neighbour, old.touching
    spring_t_old, spring_r_old = old.spring_t, old.spring_r
    neighbour, count_out, touching = (
        contacts.neighbour,
        contacts.neighbour_count,
        contacts.touching,
    )
    spring_t, spring_r = contacts.spring_t, contacts.spring_r
    position_at_build, solver_flags = contacts.position_at_build, contacts.flags
    i = wp.tid()
    if solver_flags[FLAG_HOLD] == HOLD_SORT:
        return  # the host sorts and builds
    world = i // contacts.world_capacity
    if solver_flags[world_flag(world, FLAG_REBUILD)] == 0:
        return  # this world keeps its lists
    position_at_build[i] = x[i]
    if flags[i] != PARTICLE_ACTIVE:
        count_out[i] = 0
        return
    xi = x[i]
    ri = radius[i]
    ci = cells[i]
    base = world * (table_mask + 2)
    capacity = solver_flags[world_flag(world, FLAG_NEIGHBOUR_CAPACITY)]
    width = neighbour.shape[0]
    carry_r = spring_r.shape[0] == width and spring_r.shape[1] == neighbour.shape[1]
    p = row_of[i]
    old_n = wp.min(count_old[p], old.capacity[world])
    n = int(0)
    for dz in range(-1, 2):
        for dy in range(-1, 2):
            for dx in range(-1, 2):
                c = wp.vec3i(ci[0] + dx, ci[1] + dy, ci[2] + dz)
                key = base + cell_hash(c, table_mask)
                for s in range(cell_start[key], cell_end[key]):
                    j = order[s]
                    cj = cells[j]
                    if j == i or cj[0] != c[0] or cj[1] != c[1] or cj[2] != c[2]:
                        continue  # itself, or another cell with the same hash
                    if half == 1 and id_new[j] < id_new[i]:
                        continue  # half lists: the pair belongs to the lower id
                    cutoff = ri + radius[j] + skin
                    if wp.length_sq(x[j] - xi) < cutoff * cutoff:
                        if n < capacity:
                            neighbour[n, i] = j
                            touching[n, i] = 0
                            spring_t[n, i] = wp.vec3(0.0)
                            if carry_r:
                                spring_r[n, i] = wp.vec3(0.0)
                            jid = id_new[j]
                            for t in range(old_n):
                                state = touching_old[t, p]
                                # Only touching entries carry history: look their partner up
                                # (a dependent, scattered read) and stop at the match.
                                if state != 0:
                                    if id_old[neighbour_old[t, p]] == jid:
                                        touching[n, i] = state
                                        spring_t[n, i] = spring_t_old[t, p]
                                        if carry_r:
                                            spring_r[n, i] = spring_r_old[t, p]
                                        break
                        n += 1
    count_out[i] = n
    if n > capacity:
        wp.atomic_max(solver_flags, world_flag(world, FLAG_NEIGHBOUR_OVERFLOW), n)
        wp.atomic_max(solver_flags, FLAG_NEIGHBOUR_OVERFLOW, n)
        solver_flags[FLAG_HOLD] = HOLD_OVERFLOW


@wp.func
def free_wall_slot(contacts: Contacts, h: int, i: int):
    """Free wall history slot h of particle i (if held): no wall, no spring, no bridge."""
    if contacts.wall_slot_wall[h, i] >= 0:
        contacts.wall_slot_wall[h, i] = -1
        contacts.wall_slot_spring_t[h, i] = wp.vec3(0.0)
        contacts.wall_slot_spring_r[h, i] = wp.vec3(0.0)
        contacts.wall_slot_state[h, i] = 0


@wp.func
def add_wall_candidate(contacts: Contacts, i: int, n: int, code: int, capacity: int):
    """Candidate ``n`` of particle i is element ``code`` (if it fits its world's
    ``capacity``); returns n + 1."""
    if n < capacity:
        contacts.wall_candidate[n, i] = code
    return n + 1


@wp.func
def bridged_slot(contacts: Contacts, i: int, wall: int, normal: wp.vec3, bridged: int):
    """The bridged history slot (bits of ``bridged``) of particle i on wall body ``wall``
    whose normal is within 45 deg of the element's, or -1."""
    for h in range(contacts.wall_slot_wall.shape[0]):
        if (bridged & (int(1) << h)) != 0 and contacts.wall_slot_wall[h, i] == wall:
            if wp.dot(normal, contacts.wall_slot_normal[h, i]) > SIDE_MATCH:
                return h
    return -1


@wp.kernel(enable_backward=False)
def build_wall_candidates(
    x: wp.array(dtype=wp.vec3),
    radius: wp.array(dtype=float),
    flags: wp.array(dtype=int),
    world_walls: wp.array(dtype=Walls),
    half_skin: float,
    bridge_reach: float,
    mode: int,
    contacts: Contacts,
):
    """The wall elements particle i can touch, or stay bridged to, before the next build.

    A particle moves at most ``half_skin`` (half the wall skin) between builds, so: every
    element within its radius plus that (a contact, or a bridge formed at contact); and, for
    each liquid bridge it holds now, the elements of that surface (same wall body, same side
    within 45 deg) within the bridge's reach plus half the skin and within a wall skin of
    that surface's nearest element (the one a bridge stretches to cannot change to one
    farther than that). On a finely tessellated wall this lists a few triangles, not the
    hundreds within a bridge's reach. (A bridge that forms at a contact after the build
    stretches to the element it formed on, not always the nearest, until the next build.)
    Planes and cylinders (few, and cheap) are listed within the larger reach. A particle with
    none frees its wall history slots here, so that until the next rebuild the step has
    nothing to do for it (its candidates change only here)."""
    i = wp.tid()
    if contacts.flags[FLAG_HOLD] == HOLD_SORT:
        return  # the host sorts and builds
    world = i // contacts.world_capacity
    full = contacts.flags[world_flag(world, FLAG_REBUILD)]
    if mode == BUILD_ALL and full == 0:
        return  # this world keeps its lists
    alone = contacts.flags[world_flag(world, FLAG_WALL_REBUILD)] != 0 and full == 0
    if mode == BUILD_WALLS and not alone:
        return  # a full build lists its walls, or this world keeps its candidates
    walls = world_walls[world]
    capacity = contacts.flags[world_flag(world, FLAG_WALL_CANDIDATE_CAPACITY)]
    xi = x[i]
    contacts.wall_position_at_build[i] = xi
    if flags[i] != PARTICLE_ACTIVE:
        contacts.wall_candidate_count[i] = 0
        return
    near = radius[i] + half_skin
    bridged = int(0)
    for s in range(contacts.wall_slot_wall.shape[0]):
        if contacts.wall_slot_wall[s, i] >= 0:
            if (contacts.wall_slot_state[s, i] & TOUCH_BRIDGE) != 0:
                bridged = bridged | (int(1) << s)
    reach = near
    if bridged != 0:
        reach = wp.max(near, radius[i] + bridge_reach + half_skin)
    n = int(0)
    if walls.triangle_count > 0:
        nearest = vec8f(1.0e30)
        far = int(0)  # a bridged surface has elements beyond the contact reach
        ext = wp.vec3(reach)
        query = wp.mesh_query_aabb(walls.mesh, xi - ext, xi + ext)
        t = int(0)
        while wp.mesh_query_aabb_next(query, t):
            p, normal, d, wb, ori = candidate_element(walls, t, xi)
            if d < near:
                n = add_wall_candidate(contacts, i, n, t, capacity)
            if d < reach and bridged != 0:
                h = bridged_slot(contacts, i, wb, normal, bridged)
                if h >= 0:
                    nearest[h] = wp.min(nearest[h], d)
                    far = far | int(d >= near)
        if far == 1:
            skin = 2.0 * half_skin
            query = wp.mesh_query_aabb(walls.mesh, xi - ext, xi + ext)
            while wp.mesh_query_aabb_next(query, t):
                p, normal, d, wb, ori = candidate_element(walls, t, xi)
                if d >= near and d < reach:
                    h = bridged_slot(contacts, i, wb, normal, bridged)
                    if h >= 0:
                        if d <= nearest[h] + skin:
                            n = add_wall_candidate(contacts, i, n, t, capacity)
    wide = wp.max(near, radius[i] + bridge_reach)
    for k in range(walls.plane_count):
        if wp.dot(xi - walls.plane_point[k], walls.plane_normal[k]) < wide:
            n = add_wall_candidate(contacts, i, n, walls.triangle_count + k, capacity)
    for k in range(walls.cylinder_count):
        rel = xi - walls.cyl_centre[k]
        along = wp.dot(rel, walls.cyl_axis[k])
        rho = wp.length(rel - walls.cyl_axis[k] * along)
        close = False
        if walls.cyl_inside[k] == 1:
            close = walls.cyl_radius[k] - rho < wide
            close = close and wp.abs(along) < walls.cyl_half_length[k] + wide
        else:
            close = rho - walls.cyl_radius[k] < wide
            close = close and wp.abs(along) - walls.cyl_half_length[k] < wide
        if close:
            code = walls.triangle_count + walls.plane_count + k
            n = add_wall_candidate(contacts, i, n, code, capacity)
    contacts.wall_candidate_count[i] = n
    if n == 0:
        for q in range(contacts.wall_slot_wall.shape[0]):
            free_wall_slot(contacts, q, i)
    if n > capacity:
        wp.atomic_max(contacts.flags, world_flag(world, FLAG_WALL_CANDIDATE_OVERFLOW), n)
        wp.atomic_max(contacts.flags, FLAG_WALL_CANDIDATE_OVERFLOW, n)
        contacts.flags[FLAG_HOLD] = HOLD_OVERFLOW


@wp.kernel(enable_backward=False)
def gather_vec3(
    src: wp.array(dtype=wp.vec3), order: wp.array(dtype=int), dst: wp.array(dtype=wp.vec3)
):
    i = wp.tid()
    dst[i] = src[order[i]]


@wp.kernel(enable_backward=False)
def gather_float(
    src: wp.array(dtype=float), order: wp.array(dtype=int), dst: wp.array(dtype=float)
):
    i = wp.tid()
    dst[i] = src[order[i]]


@wp.kernel(enable_backward=False)
def gather_int(src: wp.array(dtype=int), order: wp.array(dtype=int), dst: wp.array(dtype=int)):
    i = wp.tid()
    dst[i] = src[order[i]]


@wp.kernel(enable_backward=False)
def gather_columns_int(
    src: wp.array2d(dtype=int), order: wp.array(dtype=int), dst: wp.array2d(dtype=int)
):
    k, i = wp.tid()
    dst[k, i] = src[k, order[i]]


@wp.kernel(enable_backward=False)
def gather_columns_vec3(
    src: wp.array2d(dtype=wp.vec3), order: wp.array(dtype=int), dst: wp.array2d(dtype=wp.vec3)
):
    k, i = wp.tid()
    dst[k, i] = src[k, order[i]]


@wp.kernel(enable_backward=False)
def keep_unsorted(
    order: wp.array(dtype=int), sorted_worlds: wp.array(dtype=int), world_capacity: int
):
    """The sort's order left as it is in the worlds not due a sort."""
    i = wp.tid()
    if sorted_worlds[i // world_capacity] == 0:
        order[i] = i


@wp.kernel(enable_backward=False)
def world_capacities(flags: wp.array(dtype=int), capacity: wp.array(dtype=int)):
    """Each world's neighbour capacity (one thread a world), as the lists are built now."""
    w = wp.tid()
    capacity[w] = flags[world_flag(w, FLAG_NEIGHBOUR_CAPACITY)]


@wp.kernel(enable_backward=False)
def hold_if_sort_due(flags: wp.array(dtype=int), sort_interval: int, worlds: int):
    """Before a rebuild inside a graph (single thread): hold the steps if the spatial sort is
    due in a world that rebuilds, so the host sorts at the rebuild, as stepping without a
    graph does."""
    if sort_interval > 0:
        for w in range(worlds):
            if flags[world_flag(w, FLAG_REBUILD)] != 0:
                built = flags[world_flag(w, FLAG_REBUILDS)]
                if built - flags[world_flag(w, FLAG_REBUILDS_AT_SORT)] >= sort_interval:
                    flags[FLAG_HOLD] = HOLD_SORT


@wp.kernel(enable_backward=False)
def end_rebuild(flags: wp.array(dtype=int), worlds: int):
    """After a build (single thread): clear the rebuild requests of the worlds built (their
    wall candidates are new too) and count their builds, unless the build was left to the
    host; the batch still asks for wall candidates where a world does."""
    if flags[FLAG_HOLD] != HOLD_SORT:
        walls = int(0)
        for w in range(worlds):
            if flags[world_flag(w, FLAG_REBUILD)] != 0:
                flags[world_flag(w, FLAG_REBUILD)] = 0
                flags[world_flag(w, FLAG_WALL_REBUILD)] = 0
                flags[world_flag(w, FLAG_REBUILDS)] = flags[world_flag(w, FLAG_REBUILDS)] + 1
            walls = walls | flags[world_flag(w, FLAG_WALL_REBUILD)]
        flags[FLAG_REBUILD] = 0
        flags[FLAG_WALL_REBUILD] = walls


@wp.kernel(enable_backward=False)
def end_wall_rebuild(flags: wp.array(dtype=int), worlds: int):
    """After a wall-candidate build (single thread): clear the requests of the worlds built
    and count their builds, unless the build was left to the host (the worlds that also ask
    for a full build keep theirs for it)."""
    if flags[FLAG_HOLD] != HOLD_SORT:
        for w in range(worlds):
            alone = flags[world_flag(w, FLAG_REBUILD)] == 0  # else a full build lists them
            if flags[world_flag(w, FLAG_WALL_REBUILD)] != 0 and alone:
                flags[world_flag(w, FLAG_WALL_REBUILD)] = 0
                count = flags[world_flag(w, FLAG_WALL_REBUILDS)]
                flags[world_flag(w, FLAG_WALL_REBUILDS)] = count + 1
        flags[FLAG_WALL_REBUILD] = 0
