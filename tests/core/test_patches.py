"""Surface patches: the wear map on the walls, independent of how they are tessellated.

References: the exact areas of a rectangle cut by a cube grid (geometry by hand), the same
impacts on a plate of 2 and of 2,048 irregular triangles (their patch energies must be equal,
as the impacts are), 1/2 m v^2 per impact, the sliding sphere's friction loss m v0^2 / 7 and
Archard's law by hand.
"""

import numpy as np
import trimesh

from dem_twin.core.patches import build_layout, locate

from .helpers import RIGID, ROCK, make

SIZE = 0.05


def _plate_mesh(fine: bool, x0=0.01, y0=0.02, lx=1.0, ly=0.6, z=0.013) -> trimesh.Trimesh:
    """A flat plate, as 2 triangles or as 2,048 irregular ones (subdivided, then the inside
    vertices moved at random within the plane)."""
    v = np.array([[x0, y0, z], [x0 + lx, y0, z], [x0 + lx, y0 + ly, z], [x0, y0 + ly, z]])
    mesh = trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False)
    if not fine:
        return mesh
    for _ in range(5):
        mesh = mesh.subdivide()
    verts = mesh.vertices.copy()
    inside = (
        (verts[:, 0] > x0 + 1e-9)
        & (verts[:, 0] < x0 + lx - 1e-9)
        & (verts[:, 1] > y0 + 1e-9)
        & (verts[:, 1] < y0 + ly - 1e-9)
    )
    rng = np.random.default_rng(3)
    verts[inside, :2] += rng.uniform(-0.004, 0.004, (inside.sum(), 2))
    return trimesh.Trimesh(verts, mesh.faces, process=False)


def _rectangle_cut(x0, x1, y0, y1, ox, oy, size):
    """Areas of the rectangle [x0, x1] x [y0, y1] inside each grid square of ``size`` from
    (ox, oy), by hand: the product of the overlaps along x and along y."""

    def overlaps(a, b, o):
        k = np.arange(int(np.floor((a - o) / size)), int(np.floor((b - o) / size)) + 1)
        lo, hi = o + k * size, o + (k + 1) * size
        return np.clip(np.minimum(hi, b) - np.maximum(lo, a), 0, None)

    return np.sort(np.outer(overlaps(x0, x1, ox), overlaps(y0, y1, oy)).ravel())


def test_plate_patches_have_the_exact_areas_at_any_tessellation():
    """Patches of 50 mm on a 1.0 x 0.6 m plate (its edges 35 mm into the first squares, so no
    sliver): every patch area is the rectangle's overlap with its square, for 2 triangles and
    for 2,048, and a tilted copy gives the same patches at both tessellations."""
    x0, y0 = 0.01, 0.02
    expected = _rectangle_cut(x0, x0 + 1.0, y0, y0 + 0.6, x0 - SIZE / 2, y0 - SIZE / 2, SIZE)
    layouts = []
    for fine in (False, True):
        mesh = _plate_mesh(fine)
        layout = build_layout(mesh.triangles, np.zeros(len(mesh.faces), int), SIZE)
        np.testing.assert_allclose(np.sort(layout.area), expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(np.abs(layout.normal[:, 2]), 1.0, rtol=1e-12)
        tilt = trimesh.transformations.rotation_matrix(np.radians(37.0), [1, 0.3, 0])
        tilted = mesh.copy().apply_transform(tilt)
        layouts.append(build_layout(tilted.triangles, np.zeros(len(tilted.faces), int), SIZE))
    coarse, fine = layouts
    assert coarse.count == fine.count
    order_c = np.lexsort(np.round(coarse.centre, 6).T)
    order_f = np.lexsort(np.round(fine.centre, 6).T)
    np.testing.assert_allclose(coarse.area[order_c], fine.area[order_f], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(coarse.centre[order_c], fine.centre[order_f], atol=1e-9)
    np.testing.assert_allclose(coarse.area.sum(), 0.6, rtol=1e-12)


def test_a_strip_narrower_than_a_patch_is_cut_by_the_cubes_not_chained_into_one_patch():
    """A 2 m strip 10 mm wide: every piece of it is a sliver (0.2 of a patch's area), with no
    whole patch to join, so each cube's piece stays a patch of its own, of the area the cube
    cuts (by hand); merged sliver into sliver, it became a few patches a metre long."""
    mesh = _plate_mesh(False, lx=2.0, ly=0.01)
    layout = build_layout(mesh.triangles, np.zeros(len(mesh.faces), int), SIZE)
    origin = mesh.vertices.min(axis=0) - 0.5 * SIZE
    expected = _rectangle_cut(0.01, 2.01, 0.02, 0.03, origin[0], origin[1], SIZE)
    np.testing.assert_allclose(np.sort(layout.area), expected[expected > 0], rtol=1e-9)


def test_no_patch_of_a_plant_scene_reaches_beyond_the_cubes_around_its_own():
    """On the shipped roll feeder and 1004 chute, every piece of surface (its centroid) lies
    within three patch sizes of its patch's centre: a patch is one cube's surface and the
    slivers of the 26 around it (the bound: 1.5 times a cube's diagonal, 2.6 sizes, from a
    centre inside the block's middle cube), never a chain of slivers along a plate's edge (up
    to 26 sizes)."""
    from pathlib import Path

    import dem_twin
    from dem_twin.build import build
    from dem_twin.core.patches import surface_pieces
    from dem_twin.scene import load_scene

    scenes = Path(dem_twin.__file__).parent.parent / "config" / "scenes"
    for scene in ("roll_feeder", "chute_1004"):
        spec = build(load_scene(scenes / f"{scene}.yaml")).spec
        size = spec.grid.patch_size
        tris = np.asarray(spec.triangles, float).reshape(-1, 3, 3)
        layout = build_layout(tris, spec.triangle_wall, size)
        points, _, normals, tri = surface_pieces(tris, layout.origin, size)
        patch = locate(layout, points, normals, np.asarray(spec.triangle_wall)[tri])
        reach = np.linalg.norm(points - layout.centre[patch], axis=1)
        assert reach.max() < 3 * size, scene


def test_corner_of_two_plates_in_one_cube_is_two_patches():
    """Two plates meeting at 90 deg inside the same cubes: the patches of each plate keep
    their own normal, and a point is located on the plate its normal faces."""
    floor = trimesh.Trimesh([[0, 0, 0], [0.3, 0, 0], [0.3, 0.3, 0], [0, 0.3, 0]],
                            [[0, 1, 2], [0, 2, 3]], process=False)  # fmt: skip
    wall = trimesh.Trimesh([[0.01, 0, 0], [0.01, 0.3, 0], [0.01, 0.3, 0.3], [0.01, 0, 0.3]],
                           [[0, 1, 2], [0, 2, 3]], process=False)  # fmt: skip
    tris = np.concatenate([floor.triangles, wall.triangles])
    layout = build_layout(tris, np.zeros(4, int), SIZE)
    np.testing.assert_allclose(layout.area.sum(), 0.18, rtol=1e-12)
    vertical = np.abs(layout.normal[:, 0]) > 0.99
    flat = np.abs(layout.normal[:, 2]) > 0.99
    assert np.all(vertical | flat)
    np.testing.assert_allclose(layout.area[vertical].sum(), 0.09, rtol=1e-12)
    p = locate(layout, [[0.012, 0.1, 0.002], [0.012, 0.1, 0.002]], [[0, 0, 1], [1, 0, 0]], 0)
    assert flat[p[0]] and vertical[p[1]]


def _scene(tmp_path, mesh, particles, gravity=(0, 0, 0), friction=0.5):
    path = tmp_path / f"plate_{len(mesh.faces)}.stl"
    mesh.copy().apply_scale(1000.0).export(path)
    wall = {**RIGID, "restitution": 0.5, "friction": friction}
    return {
        "gravity": list(gravity),
        "materials": {"rock": {**ROCK, "friction": friction}, "wall": wall},
        "particles": particles,
        "sensors": {
            "impact_grid": {"lower": [0, 0, -0.05], "upper": [1.1, 0.7, 0.1], "cell_size": 0.1},
            "patch_size": SIZE,
        },
        "meshes": [{"name": "plate", "file": str(path), "units": "mm", "material": "wall"}],
        "solver": {"time_step_factor": 0.05, "characteristic_velocity": 6.0},
    }


def test_the_same_impacts_give_the_same_patch_map_on_2_and_2048_triangles(tmp_path):
    """A rain of 60 spheres (apart: none touches another) at known points and speeds onto
    the plate: each patch holds 1/2 m v_n^2 of the impacts inside it (by hand, from each
    impact point's square), and the maps on the 2- and the 2,048-triangle plate are equal."""
    rng = np.random.default_rng(5)
    r, z = 0.006, 0.013
    gx, gy = np.meshgrid(np.linspace(0.07, 0.95, 10), np.linspace(0.07, 0.57, 6))
    xy = np.column_stack([gx.ravel(), gy.ravel()]) + rng.uniform(-0.03, 0.03, (60, 2))
    vz = -rng.uniform(1.0, 5.0, 60)
    parts = [
        {"position": [x, y, z + r * 1.001], "velocity": [0, 0, v], "radius": r,
         "material": "rock"}
        for (x, y), v in zip(xy, vz, strict=True)
    ]  # fmt: skip
    maps = []
    for fine in (False, True):
        twin = make(_scene(tmp_path, _plate_mesh(fine), parts))
        twin.run(0.01)
        window = twin.sensor_window()
        meta = twin.patch_meta()
        energy = window["window"]["patch_impact_energy"][: len(meta["area"])]
        mass = twin.particles()["mass"][0]
        size = meta["size"]
        origin = np.array([0.01, 0.02]) - size / 2  # the plate's lowest corner less half
        square = np.floor((xy - origin) / size).astype(int)
        by_hand = {}
        for sq, v in zip(map(tuple, square), vz, strict=True):
            by_hand[sq] = by_hand.get(sq, 0.0) + 0.5 * mass * v * v
        centres = np.floor((meta["centre"][:, :2] - origin) / size).astype(int)
        got = {tuple(c): e for c, e in zip(centres, energy, strict=True) if e > 0}
        assert got.keys() == by_hand.keys()
        for key, value in by_hand.items():
            np.testing.assert_allclose(got[key], value, rtol=1e-4)
        assert window["window"]["patch_unmapped"][0] == 0
        maps.append(dict(got))
    for key, value in maps[0].items():
        np.testing.assert_allclose(maps[1][key], value, rtol=1e-5)


def test_sliding_sphere_wears_its_patches_by_archard(tmp_path):
    """A sphere sliding then rolling on the plate: the patches' shear work sums to the
    friction loss m v0^2 / 7, and the patch wear rate is k W / (H A T) by hand."""
    r, v0 = 0.01, 1.0
    part = [{"position": [0.2, 0.3, 0.013 + r * 0.9995], "velocity": [v0, 0, 0], "radius": r,
             "material": "rock"}]  # fmt: skip
    s = _scene(tmp_path, _plate_mesh(True), part, gravity=(0, 0, -9.81), friction=0.3)
    s["materials"]["wall"].update(hardness=2e9, archard_coefficient=1e-4, finnie_coefficient=0)
    twin = make(s)
    twin.run(0.2)
    window = twin.sensor_window()
    mass = twin.particles()["mass"][0]
    work = window["cumulative"]["patch_shear_work"]
    np.testing.assert_allclose(work.sum(), mass * v0**2 / 7, rtol=0.02)
    assert np.count_nonzero(work) >= 3  # it slid about 86 mm: over several 50 mm squares
    patch_map = twin.patch_map(window)
    area = twin.patch_meta()["area"]
    span = window["end"]
    by_hand = 1e-4 * work[: len(area)] / 2e9 / (area * span) * 8760 * 3600 * 1e3
    np.testing.assert_allclose(patch_map["wear_rate"], by_hand, rtol=1e-6)
