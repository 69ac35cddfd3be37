"""Wall contacts belong to surface features, not triangles: a sphere on a smooth surface is one
contact however the surface is tessellated, a crease or corner keeps a contact per face, and a
feature on the far side of a gap is never taken for the wall the sphere came from.

References: Hertz's static overlap under a known load, ``delta = (3 F / (4 E* sqrt(R)))^(2/3)``
with ``E* = E / (1 - nu^2)`` on a rigid wall; the loads from statics (a V-groove takes
``m g / (2 cos 45 deg)`` on each face, a box corner ``m g / sqrt(3)`` on each of three); the
analytic plane (a wet sphere on a tessellated plate as on a plane); energy (no contact gives a
resting sphere energy).
"""

import numpy as np
import pytest
import trimesh

from .helpers import make
from .test_walls import LIME, STEEL

R = 0.01
MASS = 4.0 / 3.0 * np.pi * R**3 * LIME["density"]
E_STAR = LIME["youngs_modulus"] / (1.0 - LIME["poisson_ratio"] ** 2)


def hertz_overlap(force: float) -> float:
    """Static Hertz overlap [m] of the sphere on a rigid flat wall under ``force`` [N]."""
    return (3.0 * force / (4.0 * E_STAR * np.sqrt(R))) ** (2.0 / 3.0)


def _fine_square(size: float, cells: int, subdivisions: int = 0) -> trimesh.Trimesh:
    """A square plate at z = 0 [m], cells x cells quads, each halved, then subdivided."""
    xs = np.linspace(-size / 2, size / 2, cells + 1)
    vx, vy = np.meshgrid(xs, xs, indexing="ij")
    vertices = np.stack([vx.ravel(), vy.ravel(), np.zeros(vx.size)], axis=1)
    faces = []
    for i in range(cells):
        for j in range(cells):
            a, b = i * (cells + 1) + j, (i + 1) * (cells + 1) + j
            faces += [[a, b, b + 1], [a, b + 1, a + 1]]
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    for _ in range(subdivisions):
        mesh = mesh.subdivide()
    return mesh


def _mesh_entry(mesh: trimesh.Trimesh, path, name="walls") -> dict:
    mesh = mesh.copy()
    mesh.apply_scale(1000.0)  # as CAD exports: millimetres
    mesh.export(path)
    return {"name": name, "file": str(path), "units": "mm", "material": "steel"}


def _scene(particles, walls: dict, gravity=(0, 0, -9.81), lime=None, **extra) -> dict:
    return {
        "gravity": list(gravity),
        "materials": {"lime": dict(lime or LIME), "steel": dict(STEEL)},
        "particles": particles,
        **walls,
        "solver": {"sort_interval": 0, "time_step_factor": 0.1, **extra.pop("solver", {})},
        **extra,
    }


def _rest(scene: dict, seconds: float = 0.3):
    twin = make(scene)
    twin.run(seconds)
    return twin


def _clean(twin) -> None:
    """No anomaly of any kind in the run so far."""
    a = twin.diagnostics()["anomalies"]
    assert a["lost_particles"] == a["dropped_wall_contacts"] == a["deep_overlaps"] == 0, a
    assert a["implausible_impacts"] == 0, a


@pytest.mark.parametrize("where", [(0.0, 0.0), (0.01, 0.0025), (0.0031, 0.0047)])
def test_rests_on_a_fine_plate_as_hertz_says(tmp_path, where):
    """On a plate of 8,192 triangles 2.5 mm across (a 20 mm sphere covers dozens), over a
    vertex of eight, on an edge and inside a face: the static overlap under its weight."""
    plate = _mesh_entry(_fine_square(0.2, 16, subdivisions=3), tmp_path / "plate.stl")
    part = {"position": [*where, R], "radius": R, "material": "lime"}
    twin = _rest(_scene([part], {"meshes": [plate]}))
    overlap = R - twin.particles()["position"][0, 2]
    np.testing.assert_allclose(overlap, hertz_overlap(MASS * 9.81), rtol=2e-3)
    _clean(twin)


def test_rests_in_a_finely_tessellated_trough_as_on_one_surface(tmp_path):
    """At the bottom of a trough (a concave cylinder of 0.1 m radius) cut into facets of
    0.05 mm, ten times finer than the contact's own width: one contact, the Hertz overlap
    of one wall under the weight (not a share of it for each facet)."""
    angles = np.linspace(-np.pi / 2 - 0.5, -np.pi / 2 + 0.5, 2001)  # 0.05 mm facets
    ring = np.stack([np.zeros_like(angles), 0.1 * np.cos(angles), 0.1 * np.sin(angles)], 1)
    ends = [ring + [-0.05, 0, 0], ring + [0.05, 0, 0]]
    vertices = np.concatenate(ends)
    n = len(angles)
    faces = [[k, k + 1, n + k + 1] for k in range(n - 1)]
    faces += [[k, n + k + 1, n + k] for k in range(n - 1)]
    trough = _mesh_entry(trimesh.Trimesh(vertices, faces, process=False), tmp_path / "t.stl")
    part = {"position": [0.0, 0.0, -0.1 + R], "radius": R, "material": "lime"}
    twin = _rest(_scene([part], {"meshes": [trough]}))
    x = twin.particles()["position"][0]
    overlap = R - (0.1 - np.hypot(x[1], x[2]))
    np.testing.assert_allclose(overlap, hertz_overlap(MASS * 9.81), rtol=5e-3)
    _clean(twin)


def _plane_mesh(normal, point, size=0.1, cells=8, subdivisions=2) -> trimesh.Trimesh:
    """A finely cut square plate through ``point`` with unit ``normal`` [m]."""
    mesh = _fine_square(size, cells, subdivisions)
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    rotation = trimesh.geometry.align_vectors([0, 0, 1], normal)
    mesh.apply_transform(rotation)
    mesh.apply_translation(point)
    return mesh


def test_crease_keeps_a_contact_per_face(tmp_path):
    """In a 90 deg V-groove whose faces are cut into 2,048 triangles each, the sphere rests
    on both faces, each taking m g / (2 cos 45 deg): its centre sits (R - delta) / cos 45 deg
    above the groove's line."""
    c = np.cos(np.pi / 4)
    a = _plane_mesh([c, 0, c], [-0.035, 0, 0.035])
    b = _plane_mesh([-c, 0, c], [0.035, 0, 0.035])
    groove = _mesh_entry(trimesh.util.concatenate([a, b]), tmp_path / "v.stl")
    part = {"position": [0.0, 0.001, R / c], "radius": R, "material": "lime"}
    twin = _rest(_scene([part], {"meshes": [groove]}))
    x = twin.particles()["position"][0]
    delta = hertz_overlap(MASS * 9.81 / (2 * c))
    np.testing.assert_allclose(x[2], (R - delta) / c, rtol=0, atol=0.01 * delta)
    np.testing.assert_allclose(x[0], 0.0, atol=0.01 * delta)
    _clean(twin)


def test_corner_keeps_a_contact_per_face(tmp_path):
    """In the corner of three plates (a box's, each cut finely), with gravity along the
    corner's diagonal, each face takes m g / sqrt(3): the centre sits R - delta from each."""
    faces = [
        _plane_mesh([1, 0, 0], [0.0, 0.05, 0.05]),
        _plane_mesh([0, 1, 0], [0.05, 0.0, 0.05]),
        _plane_mesh([0, 0, 1], [0.05, 0.05, 0.0]),
    ]
    corner = _mesh_entry(trimesh.util.concatenate(faces), tmp_path / "corner.stl")
    g = -9.81 * np.ones(3) / np.sqrt(3)
    part = {"position": [R * 1.2, R * 1.1, R * 1.3], "radius": R, "material": "lime"}
    twin = _rest(_scene([part], {"meshes": [corner]}, gravity=g))
    delta = hertz_overlap(MASS * 9.81 / np.sqrt(3))
    np.testing.assert_allclose(twin.particles()["position"][0], R - delta, atol=0.01 * delta)
    _clean(twin)


WET = {**LIME, "moisture": 5.0}


def test_wet_sphere_rolls_across_a_fine_plate_as_on_a_plane(tmp_path):
    """A wet sphere (its bridge reaches 10 mm: hundreds of triangles) dropped and sliding
    across a plate of 8,192 triangles, against the analytic plane: the same path to within a
    hundredth of the static overlap, the same impacts (a triangle's edge is not one), no
    anomaly."""
    grid = {"impact_grid": {"lower": [-0.2, -0.2, -0.05], "upper": [0.2, 0.2, 0.05],
                            "cell_size": 0.05}}  # fmt: skip
    part = {"position": [-0.06, -0.05, R + 0.002], "velocity": [0.4, 0.3, 0.0], "radius": R,
            "material": "lime"}  # fmt: skip
    plate = _mesh_entry(_fine_square(0.2, 16, subdivisions=3), tmp_path / "plate.stl")
    plane = {"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel"}
    paths, impacts = [], []
    for walls in ({"meshes": [plate]}, {"planes": [plane]}):
        s = _scene([part], walls, lime=WET, sensors=grid, domain={"lower": [-1] * 3,
                   "upper": [1] * 3})  # fmt: skip
        twin = make(s)
        z = []
        for _ in range(40):
            twin.run(0.006)
            z.append(twin.particles()["position"][0, 2])
        paths.append(np.array(z))
        impacts.append(int(twin.sensor_window()["cumulative"]["impact_count"].sum()))
        _clean(twin)
    assert twin.particles()["position"][0, 0] > 0.0  # it crossed many triangles
    static = hertz_overlap(MASS * 9.81)
    np.testing.assert_allclose(paths[0], paths[1], atol=0.01 * static)
    assert impacts[0] == impacts[1] >= 1


def test_edge_across_a_gap_is_not_taken_for_the_wall_the_sphere_left(tmp_path):
    """The demo chute's 4,992 J impact, reduced: a wet lump bridged to the top edge of one
    plate drifts towards the bottom edge of another plate of the same wall, across a gap,
    along the line joining the two edges, so the far edge's contact normal is exactly the
    near edge's reversed. The far edge is a new feature (it is not touched: no force), never
    the near one crossed (a false overlap of several radii, the lump fired off at 300 m/s).
    Reference: energy, the lump drifts as it was set going; geometry, the true overlaps."""
    lower = [(-0.3, -0.1, -0.2), (-0.3, 0.1, -0.2), (-0.3, 0.1, 0.0), (-0.3, -0.1, 0.0)]
    upper = [(-0.27, -0.1, 0.069), (-0.27, 0.1, 0.069), (-0.27, 0.1, 0.3), (-0.27, -0.1, 0.3)]
    v = np.array(lower + upper, float)
    mesh = trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]], process=False)
    walls = {"meshes": [_mesh_entry(mesh, tmp_path / "gap.stl", "chute")]}
    edge_a, edge_b = np.array([-0.3, 0.0, 0.0]), np.array([-0.27, 0.0, 0.069])
    u = (edge_b - edge_a) / np.linalg.norm(edge_b - edge_a)
    r = 0.029
    start = edge_a + u * (r * 0.999)  # just touching the near edge: a bridge forms
    speed = 0.02
    part = {"position": start.tolist(), "velocity": (speed * u).tolist(), "radius": r,
            "material": "lime"}  # fmt: skip
    s = _scene([part], walls, gravity=(0, 0, 0), lime={**WET, "moisture": 10.0})
    twin = make(s)
    gap = np.linalg.norm(edge_b - edge_a) - r  # from the centre to the far edge
    assert r < gap - 0.4 * speed < gap < r + twin.solver.params.bridge_reach  # in reach only
    for _ in range(40):
        twin.run(0.01)
        p = twin.particles()
        x, v = p["position"][0], p["velocity"][0]
        assert np.linalg.norm(v) < 1.5 * speed, (twin.time, v)
    true = max(r - np.linalg.norm(x - edge_a), r - np.linalg.norm(x - edge_b), 0.0)
    assert twin.diagnostics()["max_overlap_ratio"] <= true / r + 0.01
    _clean(twin)
