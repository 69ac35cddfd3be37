"""STEP import: the shipped plants' STEP assemblies against the STL parts exported with them.

References: the distance from points on one surface to the other, by brute force (every
triangle's closest point, Ericson's region tests, in numpy), within the two tessellations'
chord errors; the unit the STEP file declares.
"""

import json
from pathlib import Path

import numpy as np
import pytest
import trimesh

from dem_twin.scene.meshes import load_mesh, step_units
from dem_twin.scene.reader import SceneError

MESHES = Path(__file__).resolve().parents[2] / "meshes"
STEPS = sorted(MESHES.glob("*/*.step"))


def closest_distances(points: np.ndarray, tris: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Distance from each point [N, 3] to the nearest of triangles [T, 3, 3], brute force."""
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    ab, ac = b - a, c - a
    out = np.empty(len(points))
    for s in range(0, len(points), chunk):
        p = points[s : s + chunk, None, :]
        ap = p - a
        d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
        bp = p - b
        d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
        cp = p - c
        d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
        va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
        denom = np.where(va + vb + vc == 0, 1.0, va + vb + vc)
        v, w = vb / denom, vc / denom
        q = a + ab * v[..., None] + ac * w[..., None]  # inside the face
        # Edges and vertices (Ericson, Real-Time Collision Detection 5.1.5).
        t_ab = np.clip(d1 / np.where(d1 - d3 == 0, 1, d1 - d3), 0, 1)
        t_ac = np.clip(d2 / np.where(d2 - d6 == 0, 1, d2 - d6), 0, 1)
        den_bc = (d4 - d3) + (d5 - d6)
        t_bc = np.clip((d4 - d3) / np.where(den_bc == 0, 1, den_bc), 0, 1)
        on_ab = a + ab * t_ab[..., None]
        on_ac = a + ac * t_ac[..., None]
        on_bc = b + (c - b) * t_bc[..., None]
        inside = (va >= 0) & (vb >= 0) & (vc >= 0)
        cands = np.stack([q, on_ab, on_ac, on_bc], axis=0)
        dist = np.linalg.norm(cands - p[None], axis=-1)
        dist[0] = np.where(inside, dist[0], np.inf)
        out[s : s + chunk] = dist.min(axis=0).min(axis=1)
    return out


def _surface_points(tris: np.ndarray, count: int, seed: int) -> np.ndarray:
    mesh = trimesh.Trimesh(tris.reshape(-1, 3), np.arange(3 * len(tris)).reshape(-1, 3))
    points, _ = trimesh.sample.sample_surface(mesh, count, seed=seed)
    return np.asarray(points)


def test_brute_force_distance_against_a_known_triangle():
    tri = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    pts = np.array([[0.2, 0.2, 0.5], [2.0, 0, 0], [-1, -1, 0], [0.6, 0.6, 0.0]])
    expected = [0.5, 1.0, np.sqrt(2), np.sqrt(2) * 0.1]
    np.testing.assert_allclose(closest_distances(pts, tri), expected, atol=1e-12)


@pytest.mark.parametrize("step", STEPS, ids=[p.stem for p in STEPS])
def test_step_assembly_is_the_surface_of_its_stl_parts(step):
    """Each shipped STEP assembly, tessellated on loading at 1 mm, and the STL parts exported
    beside it at 1 mm chord: 1,500 points on each lie within 2.5 mm of the other (both
    chord errors and the float32 of STL), so the two files are one surface."""
    assert step_units(step) == "mm"
    parts = json.loads(step.with_suffix(".json").read_text())["parts"]
    stl = np.concatenate(
        [load_mesh(step.parent / f"{name}.stl", "mm").triangles for name in parts]
    )
    from_step = load_mesh(step, None, tolerance=1e-3).triangles
    for a, b, seed in ((from_step, stl, 1), (stl, from_step, 2)):
        d = closest_distances(_surface_points(a, 1500, seed), b)
        assert d.max() < 2.5e-3, (step.name, d.max())
    area = [trimesh.triangles.area(t).sum() for t in (from_step, stl)]
    np.testing.assert_allclose(area[0], area[1], rtol=0.01)


def test_step_units_must_agree_and_be_declared(tmp_path):
    step = STEPS[0]
    with pytest.raises(SceneError, match="STEP file is in mm"):
        load_mesh(step, "in")
    bare = tmp_path / "bare.step"
    bare.write_text("ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n")
    with pytest.raises(SceneError, match="no length unit"):
        load_mesh(bare, None)
