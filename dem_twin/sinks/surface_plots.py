"""Pictures of the wear map for a run's files: the chute rendered in 3D and coloured per
surface patch (impact power per m^2, wear rate), and each major plate unwrapped flat like the
seed's contour plots (Figs 153, 159c, 162c, 165c).

Colours are on a log scale over three decades below the largest value on the chute's own
walls: belts (and the analytic pulleys and rolls, which have no patches) are drawn but do
not set the range, so a belt's loading does not wash out the liners' map.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

DECADES = 3.0
MAJOR_PARTS = 6
"""Unwrapped views of at most this many chute parts (the most loaded)."""
VIEWS = ((25.0, -60.0), (25.0, 120.0))
"""(elevation, azimuth) [deg] of the two 3D views: from the front and from behind."""


def _norm(values: np.ndarray, ranged: np.ndarray) -> LogNorm:
    top = float(values[ranged].max()) if ranged.any() and values[ranged].max() > 0 else 1.0
    return LogNorm(vmin=top * 10**-DECADES, vmax=top, clip=True)


def _chute_walls(patches: dict) -> np.ndarray:
    """Per patch: whether it is on a chute wall (a mesh), not a belt."""
    kinds = np.array(patches["wall_kinds"])
    return kinds[np.asarray(patches["wall"], int)] == "mesh"


def render_3d(patches: dict, values: np.ndarray, label: str, path: Path, title: str,
              particles: np.ndarray | None = None) -> None:  # fmt: skip
    """The walls in two 3D views coloured by ``values`` per patch (log scale, the range set
    by the chute's walls only), with a colour bar; ``particles`` [N, 3] [m] drawn as dots."""
    vertices = np.asarray(patches["display_vertices"])
    faces = np.asarray(patches["display_faces"])
    patch = np.asarray(patches["display_patch"])
    chute = _chute_walls(patches)
    norm = _norm(values, chute & (values > 0))
    cmap = matplotlib.colormaps["inferno"]
    face_value = np.where(patch >= 0, values[np.maximum(patch, 0)], 0.0)
    rgba = cmap(norm(np.maximum(face_value, norm.vmin)))
    rgba[face_value <= 0] = (0.55, 0.55, 0.6, 0.18)  # bare wall: faint grey, see-through
    belt = (patch >= 0) & ~chute[np.maximum(patch, 0)]
    rgba[belt, 3] = 0.35  # belts faint
    fig = plt.figure(figsize=(13, 6.5))
    lo, hi = vertices.min(axis=0) - 0.05, vertices.max(axis=0) + 0.05
    for k, (elev, azim) in enumerate(VIEWS):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(vertices[faces], facecolors=rgba, linewidths=0))
        if particles is not None and len(particles):
            ax.scatter(*np.asarray(particles).T, s=0.3, c="tab:cyan", alpha=0.4, depthshade=False)
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
        ax.set_box_aspect(np.maximum(hi - lo, 1e-3))
        ax.view_init(elev=elev, azim=azim)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # a few ticks, not one per half metre
            axis.set_major_locator(MaxNLocator(5))
        ax.tick_params(labelsize=8)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.set_title(("from the front", "from behind")[k], fontsize=9)
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=fig.axes,
                       shrink=0.7, pad=0.02)  # fmt: skip
    bar.set_label(label)
    fig.suptitle(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)


CREASE_COS = float(np.cos(np.radians(25.0)))
"""Neighbouring patches whose normals differ by more than this are on different plates."""


def plates(patches: dict) -> np.ndarray:
    """A plate label per patch: patches of one wall joined where they are neighbours (centres
    within 1.5 patch sizes) and their normals differ by less than 25 deg, so the plates of a
    wall meeting at bends come apart and a rolled liner stays one plate."""
    centre = np.asarray(patches["centre"], float)
    normal = np.asarray(patches["normal"], float)
    wall = np.asarray(patches["wall"], int)
    size = float(patches["size"])
    parent = np.arange(len(centre))

    def root(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    cube = np.floor((centre - centre.min(axis=0)) / size).astype(int)
    cells: dict[tuple, list[int]] = {}
    for k, c in enumerate(map(tuple, cube)):
        cells.setdefault(c, []).append(k)
    offsets = [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)]
    for a, c in enumerate(map(tuple, cube)):
        for off in offsets:
            for b in cells.get((c[0] + off[0], c[1] + off[1], c[2] + off[2]), ()):
                if b <= a or wall[b] != wall[a]:
                    continue
                near = np.linalg.norm(centre[a] - centre[b]) < 1.5 * size
                if near and abs(normal[a] @ normal[b]) >= CREASE_COS:
                    parent[root(a)] = root(b)
    return np.array([root(k) for k in range(len(centre))])


def _plane_axes(centres: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two principal axes of points (area-weighted): the part's own plane, the first
    along its length, oriented to point up or along +x."""
    mean = np.average(centres, axis=0, weights=weights)
    cov = np.cov((centres - mean).T, aweights=weights)
    _, vecs = np.linalg.eigh(cov)
    u, v = vecs[:, 2], vecs[:, 1]
    for axis in (u, v):
        if axis[np.argmax(np.abs(axis))] < 0:
            axis *= -1
    return u, v


def flattened(patches: dict, members: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pieces of the patches ``members`` (indices; one plate) projected onto the plate's
    own plane (``_plane_axes``): triangles [F, 3, 2] [m] from the plate's lowest corner, and
    each one's patch. The pieces are the walls cut to patch size for drawing, so they tile the
    plate as its patches cover it, without the gaps that one square per patch centre leaves
    where the patch grid meets a plate at an angle."""
    centre, area = np.asarray(patches["centre"]), np.asarray(patches["area"])
    u, v = _plane_axes(centre[members], area[members])
    face_patch = np.asarray(patches["display_patch"], int)
    mine = np.isin(face_patch, members)
    corners = np.asarray(patches["display_vertices"])[np.asarray(patches["display_faces"])[mine]]
    flat = np.stack([corners @ u, corners @ v], axis=-1)
    if len(flat):
        flat -= flat.reshape(-1, 2).min(axis=0)
    return flat, face_patch[mine]


def unwrapped(patches: dict, values: np.ndarray, label: str, wall_names: list[str],
              path: Path, title: str) -> list[str]:  # fmt: skip
    """Each of the most loaded chute plates (``plates``) flattened onto its own plane
    (``flattened``), its patches coloured by ``values`` (log scale, one range for all), with
    distances along the plate in metres. Returns the plates drawn."""
    wall = np.asarray(patches["wall"], int)
    chute = _chute_walls(patches)
    centre = np.asarray(patches["centre"])
    regions, index = np.unique(plates(patches), return_inverse=True)
    load = np.bincount(index[chute], values[chute], minlength=len(regions))
    parts = [r for r in np.argsort(-load) if load[r] > 0][:MAJOR_PARTS]
    if not parts:
        return []
    per_wall = np.bincount(wall[regions], minlength=len(wall_names))
    names = {}
    for r in parts:
        w = wall[regions[r]]
        lead = centre[index == r].mean(axis=0)
        names[r] = (
            wall_names[w]
            if per_wall[w] == 1
            else (f"{wall_names[w]} at ({lead[0]:.1f}, {lead[1]:.1f}, {lead[2]:.1f}) m")
        )
    norm = _norm(values, chute & (values > 0))
    cols = min(3, len(parts))
    rows = int(np.ceil(len(parts) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False)
    for ax, r in zip(axes.ravel(), parts, strict=False):
        pieces, owner = flattened(patches, np.flatnonzero(index == r))
        lit = values[owner] > 0
        # Not antialiased: the pieces are many small triangles, whose blended edges would
        # show as a hatching of light seams.
        ax.add_collection(PolyCollection(pieces[~lit], facecolors="0.6", linewidths=0,
                                         antialiaseds=False))  # fmt: skip
        tiles = PolyCollection(pieces[lit], array=values[owner][lit], cmap="inferno", norm=norm,
                               linewidths=0, antialiaseds=False)  # fmt: skip
        ax.add_collection(tiles)
        ax.autoscale()
        ax.set_aspect("equal")
        ax.set_title(f"{names[r]} (unwrapped)", fontsize=9)
        ax.set_xlabel("along the part [m]")
        ax.set_ylabel("across [m]")
    for ax in axes.ravel()[len(parts) :]:
        ax.axis("off")
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap="inferno"), ax=axes,
                       shrink=0.8)  # fmt: skip
    bar.set_label(label)
    fig.suptitle(title)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return [names[r] for r in parts]
