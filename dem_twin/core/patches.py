"""Surface patches: the wear map's cells, laid over the walls independently of how they are
tessellated.

A patch is the part of one wall body's surface inside one cube of a grid of edge ``size``
(the scene's ``sensors.patch_size``, 50 mm by default) whose normals lie within 45 deg of each
other (so two plates meeting at a corner inside one cube are two patches; the two faces of
one sheet are one). The layout is built on the host from the surface itself: every triangle
is cut exactly by the cubes (clipped slab by slab), and the pieces' areas, centroids and
unsigned normals are summed per patch. A flat plate of 2 or 2,000 triangles thus gives the
same patches with the same areas (to rounding). Patches smaller than a quarter of ``size^2``
(slivers where a plate just clips a cube) are merged into their largest neighbour on the same
wall with a similar normal.

On the device each wall contact finds its patch from its point on the surface: the cube's
entries (found by binary search of the sorted occupied cubes) on the contact's wall, the one
whose normal is closest to the contact normal; where the contact's own cube has none (a
surface clipping a cube's corner between samples), the nearest patch centre on that wall in
the 27 cubes around it.
"""

from dataclasses import dataclass

import numpy as np
import warp as wp

from .sound_bands import NOMINAL_CENTRES, TAU_NODES

CLUSTER_COS = float(np.cos(np.radians(45.0)))
"""Samples in one cube whose (unsigned) normals are closer than 45 deg are one patch."""
SLIVER = 0.25
"""Patches below this fraction of ``size^2`` are merged into a neighbour."""
MAX_CELLS = 2**31 - 1


@dataclass
class PatchLayout:
    size: float
    """Cube edge [m]."""
    origin: np.ndarray
    """Lower corner of the cube grid [m]."""
    dims: tuple[int, int, int]
    centre: np.ndarray
    """[P, 3] area-weighted centroid [m]."""
    normal: np.ndarray
    """[P, 3] area-weighted unit normal (sign arbitrary: sheets are two-sided)."""
    area: np.ndarray
    """[P] [m^2]."""
    wall: np.ndarray
    """[P] wall body index."""
    cell_keys: np.ndarray
    """[C] sorted flat indices of the cubes that hold patches (x fastest)."""
    cell_start: np.ndarray
    """[C + 1] each cube's first entry."""
    entry_patch: np.ndarray
    """[E] patch of each (cube, normal cluster) entry."""
    entry_wall: np.ndarray
    entry_normal: np.ndarray
    """[E, 3] the entry's unit normal."""

    @property
    def count(self) -> int:
        return len(self.area)


MAX_CORNERS = 12
"""A triangle clipped by three slabs has at most 9 corners."""


def _clip(poly: np.ndarray, count: np.ndarray, axis: int, value: np.ndarray, above: bool):
    """Convex polygons [N, MAX_CORNERS, 3] with ``count`` corners each, clipped to one side of
    the planes ``x[axis] = value`` [N] (vectorised Sutherland-Hodgman)."""
    n, m = poly.shape[:2]
    k = np.arange(m)
    valid = k[None, :] < count[:, None]
    d = poly[:, :, axis] - value[:, None]
    d = d if above else -d
    nxt = np.where(k[None, :] + 1 < count[:, None], k[None, :] + 1, 0)
    b = np.take_along_axis(poly, nxt[:, :, None], axis=1)
    db = np.take_along_axis(d, nxt, axis=1)
    keep = valid & (d >= 0)
    cross = valid & ((d >= 0) != (db >= 0))
    t = np.where(cross, d / np.where(cross, d - db, 1.0), 0.0)
    hit = poly + (b - poly) * t[:, :, None]
    # Each edge emits its start (if kept) then its crossing (if any), in order.
    emit = np.stack([keep, cross], axis=2).reshape(n, 2 * m)
    verts = np.stack([poly, hit], axis=2).reshape(n, 2 * m, 3)
    slot = np.cumsum(emit, axis=1) - 1
    out = np.zeros((n, m, 3))
    rows, cols = np.nonzero(emit)
    out[rows, slot[rows, cols]] = verts[rows, cols]
    return out, emit.sum(axis=1)


def _area_centroid(poly: np.ndarray, count: np.ndarray):
    """Areas [N] and centroids [N, 3] of planar convex polygons (fans from corner 0)."""
    a = poly[:, :1]
    b, c = poly[:, 1:-1], poly[:, 2:]
    fan = np.arange(1, poly.shape[1] - 1)[None, :] < (count[:, None] - 1)
    w = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=2) * fan
    total = w.sum(axis=1)
    centroid = ((a + b + c) / 3.0 * w[:, :, None]).sum(axis=1)
    return total, centroid / np.maximum(total, 1e-300)[:, None]


def surface_pieces(triangles: np.ndarray, origin: np.ndarray, size: float):
    """The triangles [T, 3, 3] cut exactly by the cubes of edge ``size`` from ``origin``: the
    centroid, area, unit normal and triangle index of every piece (a triangle inside one cube
    is one piece; the others are clipped slab by slab along x, y and z)."""
    tris = np.asarray(triangles, float).reshape(-1, 3, 3)
    cross = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    normal = cross / np.maximum(2.0 * area, 1e-300)[:, None]
    cells = np.floor((tris - origin) / size).astype(np.int64)  # [T, corner, axis]
    whole = np.all(cells == cells[:, :1], axis=(1, 2))
    cut = np.nonzero(~whole)[0]
    poly = np.zeros((len(cut), MAX_CORNERS, 3))
    poly[:, :3] = tris[cut]
    count = np.full(len(cut), 3)
    index = cut
    for axis in range(3):
        used = np.arange(MAX_CORNERS)[None, :] < count[:, None]
        x = (poly[:, :, axis] - origin[axis]) / size
        lo = np.floor(np.where(used, x, np.inf).min(axis=1)).astype(np.int64)
        span = np.ceil(np.where(used, x, -np.inf).max(axis=1)).astype(np.int64)
        slabs = np.maximum(span - lo, 1)
        rep = np.repeat(np.arange(len(poly)), slabs)
        k = lo[rep] + (np.arange(len(rep)) - np.repeat(np.cumsum(slabs) - slabs, slabs))
        below = origin[axis] + k * size
        poly, count = _clip(poly[rep], count[rep], axis, below, True)
        poly, count = _clip(poly, count, axis, below + size, False)
        index = index[rep]
        ok = count >= 3
        poly, count, index = poly[ok], count[ok], index[ok]
    piece_area, centroid = _area_centroid(poly, count)
    ok = piece_area > 0
    points = np.concatenate([tris[whole].mean(axis=1), centroid[ok]])
    areas = np.concatenate([area[whole], piece_area[ok]])
    index = np.concatenate([np.nonzero(whole)[0], index[ok]])
    return points, areas, normal[index], index


def build_layout(triangles: np.ndarray, triangle_wall: np.ndarray, size: float) -> PatchLayout:
    """The patches of wall triangles [T, 3, 3] [m] (each on wall body ``triangle_wall``) for
    cubes of edge ``size`` [m]."""
    if not size > 0:
        raise ValueError(f"patch size must be positive, got {size}")
    tris = np.asarray(triangles, float).reshape(-1, 3, 3)
    if len(tris) == 0:
        return _empty(size)
    origin = tris.reshape(-1, 3).min(axis=0) - 0.5 * size
    q, a, n, t = surface_pieces(tris, origin, size)
    wall = np.asarray(triangle_wall, np.int64)[t]
    ijk = np.clip(np.floor((q - origin) / size).astype(np.int64), 0, None)
    dims = tuple(int(v) for v in ijk.max(axis=0) + 1)
    if np.prod(dims, dtype=np.float64) > MAX_CELLS:
        raise ValueError(
            f"patch size {size} m is too small for walls spanning {np.ptp(q, axis=0)} m: "
            "over 2^31 cubes; use a larger sensors.patch_size"
        )
    cell = ijk[:, 0] + dims[0] * (ijk[:, 1] + dims[1] * ijk[:, 2])
    cluster = _clusters(cell, wall, n, a)  # [S] cluster id per sample (cube, wall, normal)
    groups, inverse = np.unique(cluster, return_inverse=True)
    g_area = np.bincount(inverse, a)
    g_cell = np.zeros(len(groups), np.int64)
    g_cell[inverse] = cell
    g_wall = np.zeros(len(groups), np.int64)
    g_wall[inverse] = wall
    g_normal = _mean_normals(inverse, n, a, len(groups))
    target = _merge_slivers(g_cell, g_wall, g_normal, g_area, dims, size)
    patches, patch_of_group = np.unique(target, return_inverse=True)
    s_patch = patch_of_group[inverse]
    p_area = np.bincount(s_patch, a)
    centre = np.stack([np.bincount(s_patch, a * q[:, d]) for d in range(3)], 1) / p_area[:, None]
    p_wall = np.zeros(len(patches), np.int64)
    p_wall[s_patch] = wall
    order = np.argsort(g_cell, kind="stable")
    keys, start = np.unique(g_cell[order], return_index=True)
    return PatchLayout(
        size=float(size),
        origin=origin,
        dims=dims,
        centre=centre,
        normal=_mean_normals(s_patch, n, a, len(patches)),
        area=p_area,
        wall=p_wall,
        cell_keys=keys.astype(np.int32),
        cell_start=np.append(start, len(order)).astype(np.int32),
        entry_patch=patch_of_group[order].astype(np.int32),
        entry_wall=g_wall[order].astype(np.int32),
        entry_normal=g_normal[order],
    )


def _empty(size: float) -> PatchLayout:
    z3 = np.zeros((0, 3))
    zi = np.zeros(0, np.int32)
    return PatchLayout(float(size), np.zeros(3), (1, 1, 1), z3, z3, np.zeros(0), zi, zi,
                       np.zeros(1, np.int32), zi, zi, z3)  # fmt: skip


def _clusters(cell, wall, normal, area) -> np.ndarray:
    """A cluster id per sample: samples of one wall in one cube, grouped by unsigned normal
    (greedy, largest sample first: within 45 deg of a cluster's first normal joins it)."""
    key = cell * (int(wall.max()) + 1) + wall
    groups, inverse = np.unique(key, return_inverse=True)
    first = np.zeros(len(groups), np.int64)
    first[inverse[::-1]] = np.arange(len(key))[::-1]
    dots = np.abs(np.einsum("sd,sd->s", normal, normal[first[inverse]]))
    out = inverse.astype(np.int64) * 8  # up to 8 normal clusters per wall and cube
    mixed = np.unique(inverse[dots < CLUSTER_COS])
    for g in mixed:
        members = np.nonzero(inverse == g)[0]
        members = members[np.argsort(-area[members], kind="stable")]
        seeds: list[np.ndarray] = []
        for s in members:
            best = -1
            for c, seed in enumerate(seeds):
                if abs(float(normal[s] @ seed)) >= CLUSTER_COS:
                    best = c
                    break
            if best < 0 and len(seeds) < 8:
                seeds.append(normal[s])
                best = len(seeds) - 1
            out[s] = g * 8 + max(best, 0)
    return out


def _mean_normals(index, normal, area, count) -> np.ndarray:
    """Area-weighted mean unsigned normal per group (the principal axis of the normals)."""
    out = np.zeros((count, 3))
    ref = np.zeros((count, 3))
    ref[index[::-1]] = normal[::-1]  # each group's first normal fixes the sign
    sign = np.sign(np.einsum("sd,sd->s", normal, ref[index]))
    sign[sign == 0] = 1.0
    for d in range(3):
        out[:, d] = np.bincount(index, area * sign * normal[:, d], minlength=count)
    return out / np.maximum(np.linalg.norm(out, axis=1), 1e-300)[:, None]


def _merge_slivers(cell, wall, normal, area, dims, size) -> np.ndarray:
    """For each group, the group it is merged into: itself, unless it is a sliver with a
    neighbour that is not (in the 27 cubes around, on its wall, its normal within 45 deg),
    then the largest such. Slivers join whole patches only, never each other, so a patch
    reaches at most one cube beyond its own (a chain of slivers along a plate's fold or edge,
    each merged into the next, once made one patch over a metre long); a sliver with no whole
    neighbour (a strip narrower than a patch) stays a patch of its own."""
    target = np.arange(len(cell))
    nx, ny, _ = dims
    where: dict[tuple[int, int], list[int]] = {}
    for g, (c, w) in enumerate(zip(cell.tolist(), wall.tolist(), strict=True)):
        where.setdefault((c, w), []).append(g)
    sliver = area < SLIVER * size * size * (1.0 - 1e-9)  # ties stay
    for g in np.nonzero(sliver)[0]:
        c = int(cell[g])
        i, j, k = c % nx, (c // nx) % ny, c // (nx * ny)
        best, best_area = -1, 0.0
        for dk in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for di in (-1, 0, 1):
                    ii, jj, kk = i + di, j + dj, k + dk
                    if min(ii, jj, kk) < 0 or ii >= nx or jj >= ny or kk >= dims[2]:
                        continue
                    for h in where.get((ii + nx * (jj + ny * kk), int(wall[g])), ()):
                        similar = abs(float(normal[h] @ normal[g])) >= CLUSTER_COS
                        if not sliver[h] and similar and area[h] > best_area:
                            best, best_area = h, float(area[h])
        if best >= 0:
            target[g] = best
    return target


def locate(layout: PatchLayout, points, normals, walls) -> np.ndarray:
    """The patch of each surface point [N, 3] [m] with normal [N, 3] on wall [N] (the host's
    twin of the device's ``patch_index``; -1 where that wall has no patch)."""
    points = np.asarray(points, float).reshape(-1, 3)
    normals = np.asarray(normals, float).reshape(-1, 3)
    walls = np.broadcast_to(np.asarray(walls), len(points))
    out = np.full(len(points), -1, np.int64)
    if layout.count == 0:
        return out
    ijk = np.floor((points - layout.origin) / layout.size).astype(np.int64)
    dims = np.array(layout.dims)
    inside = np.all((ijk >= 0) & (ijk < dims), axis=1)
    key = ijk[:, 0] + dims[0] * (ijk[:, 1] + dims[1] * ijk[:, 2])
    c = np.clip(np.searchsorted(layout.cell_keys, key), 0, len(layout.cell_keys) - 1)
    found = inside & (layout.cell_keys[c] == key)
    start, stop = layout.cell_start[c], layout.cell_start[c + 1]
    best = np.full(len(points), -1.0)
    for off in range(int((stop - start)[found].max(initial=0))):
        e = np.minimum(start + off, len(layout.entry_patch) - 1)
        ok = found & (start + off < stop) & (layout.entry_wall[e] == walls)
        dots = np.abs(np.einsum("nd,nd->n", normals, layout.entry_normal[e]))
        better = ok & (dots > best)
        best[better] = dots[better]
        out[better] = layout.entry_patch[e][better]
    for k in np.nonzero(out < 0)[0]:  # the nearest centre on the wall (the device looks
        same = np.nonzero(layout.wall == walls[k])[0]  # only one cube around)
        if len(same):
            out[k] = same[np.argmin(np.linalg.norm(layout.centre[same] - points[k], axis=1))]
    return out


@wp.struct
class PatchGrid:
    """A ``PatchLayout`` on the device, with its accumulators."""

    origin: wp.vec3
    size: float
    nx: int
    ny: int
    nz: int
    cell_keys: wp.array(dtype=int)
    cell_start: wp.array(dtype=int)
    entry_patch: wp.array(dtype=int)
    entry_wall: wp.array(dtype=int)
    entry_normal: wp.array(dtype=wp.vec3)
    centre: wp.array(dtype=wp.vec3)
    impact_energy: wp.array(dtype=float)
    """Normal impact energy per patch [J]."""
    impact_count: wp.array(dtype=int)
    shear_work: wp.array(dtype=float)
    """Tangential work dissipated per patch [J]."""
    erosion: wp.array(dtype=float)
    """Finnie sum per patch [J]."""
    unmapped: wp.array(dtype=int)
    """Contacts on triangle walls that found no patch, shape [1]."""
    noise_plate: wp.array(dtype=float)
    """Sound model's plate term, the grains' sum n J^2 [N^2 s^2], per patch and node of
    contact duration (``sound_bands.TAU_NODES``), flat [P * TAU_NODES]."""
    noise_sphere: wp.array(dtype=float)
    """The grains' acceleration noise [J] per patch and octave band, unweighted and
    A-weighted, flat [P * BANDS * 2] (``sound_bands.sphere_kernel_table``)."""


PATCH_FIELDS = {"impact_energy": float, "impact_count": int, "shear_work": float,
                "erosion": float}  # fmt: skip
NOISE_FIELDS = {"noise_plate": (TAU_NODES,), "noise_sphere": (len(NOMINAL_CENTRES), 2)}
"""The sound model's channels and their shape per patch (float)."""


def make_patch_grid(layout: PatchLayout, device) -> PatchGrid:
    """The layout's lookup arrays and zeroed accumulators on ``device``."""
    g = PatchGrid()
    g.origin = wp.vec3(*layout.origin)
    g.size = layout.size
    g.nx, g.ny, g.nz = layout.dims
    for name in ("cell_keys", "cell_start", "entry_patch", "entry_wall"):
        values = getattr(layout, name)
        setattr(g, name, wp.array(values if len(values) else [0], dtype=int, device=device))
    for name in ("entry_normal", "centre"):
        values = getattr(layout, name)
        setattr(g, name, wp.array(values if len(values) else [(0, 0, 0)], dtype=wp.vec3,
                                  device=device))  # fmt: skip
    for name, dtype in PATCH_FIELDS.items():
        setattr(g, name, wp.zeros(max(layout.count, 1), dtype=dtype, device=device))
    g.unmapped = wp.zeros(1, dtype=int, device=device)
    for name, shape in NOISE_FIELDS.items():
        size = max(layout.count, 1) * int(np.prod(shape))
        setattr(g, name, wp.zeros(size, dtype=float, device=device))
    return g


@wp.func(inline=True)
def _find_cell(g: PatchGrid, key: int):
    """Index of cube ``key`` in the sorted occupied cubes, or -1."""
    lo = int(0)
    hi = g.cell_keys.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if g.cell_keys[mid] < key:
            lo = mid + 1
        else:
            hi = mid
    if lo < g.cell_keys.shape[0]:
        if g.cell_keys[lo] == key:
            return lo
    return -1


@wp.func(inline=True)
def patch_index(g: PatchGrid, p: wp.vec3, n: wp.vec3, wall: int):
    """The patch of wall ``wall`` holding surface point p with contact normal n, or -1."""
    d = (p - g.origin) / g.size
    ix = int(wp.floor(d[0]))
    iy = int(wp.floor(d[1]))
    iz = int(wp.floor(d[2]))
    best = int(-1)
    best_dot = float(-1.0)
    if ix >= 0 and iy >= 0 and iz >= 0 and ix < g.nx and iy < g.ny and iz < g.nz:
        c = _find_cell(g, ix + g.nx * (iy + g.ny * iz))
        if c >= 0:
            for e in range(g.cell_start[c], g.cell_start[c + 1]):
                if g.entry_wall[e] == wall:
                    dn = wp.abs(wp.dot(n, g.entry_normal[e]))
                    if dn > best_dot:
                        best_dot = dn
                        best = g.entry_patch[e]
    if best >= 0:
        return best
    nearest = float(1.0e30)  # no entry here: the nearest patch centre around this cube
    # One loop over the 27 cubes (x fastest), longer than Warp unrolls: nested loops of three
    # were unrolled into 27 inlined searches, which held the sensing kernel's registers.
    for j in range(27):
        jx = ix + j % 3 - 1
        jy = iy + (j // 3) % 3 - 1
        jz = iz + j // 9 - 1
        if jx >= 0 and jy >= 0 and jz >= 0 and jx < g.nx and jy < g.ny and jz < g.nz:
            c = _find_cell(g, jx + g.nx * (jy + g.ny * jz))
            if c >= 0:
                for e in range(g.cell_start[c], g.cell_start[c + 1]):
                    if g.entry_wall[e] == wall:
                        q = g.entry_patch[e]
                        dist = wp.length(g.centre[q] - p)
                        if dist < nearest:
                            nearest = dist
                            best = q
    return best


def read_and_reset(g: PatchGrid) -> dict[str, np.ndarray]:
    """Host copies of the patch accumulators (named ``patch_<field>``), then zero them."""
    out = {}
    for name in (*PATCH_FIELDS, "unmapped", *NOISE_FIELDS):
        arr = getattr(g, name)
        out[f"patch_{name}"] = arr.numpy().copy()
        arr.zero_()
    for name, shape in NOISE_FIELDS.items():
        out[f"patch_{name}"] = out[f"patch_{name}"].reshape(-1, *shape)
    return out
