"""A finely tessellated curved insert holds lumps thrown at it at 30 m/s.

Reference: geometry. The insert is a quarter cylinder of 0.5 m radius (an open sheet, as a CAD
export of a rolled liner), cut into about 25,000 triangles of 5 mm; a sphere that stays on the
concave side has its centre closer to the axis than the radius, at every instant.
"""

import numpy as np
import trimesh

from .helpers import RIGID, ROCK, make

RADIUS = 0.5
LENGTH = 0.6


def rolled_insert(spacing: float = 0.005) -> trimesh.Trimesh:
    """A quarter cylinder about the y axis (x >= 0, z <= 0), radius RADIUS [m], y 0..LENGTH,
    cut into squares of ``spacing`` along the arc and the axis, each halved."""
    n_arc = int(np.ceil(0.5 * np.pi * RADIUS / spacing))
    n_y = int(np.ceil(LENGTH / spacing))
    a = np.linspace(0.0, -0.5 * np.pi, n_arc + 1)
    y = np.linspace(0.0, LENGTH, n_y + 1)
    aa, yy = np.meshgrid(a, y, indexing="ij")
    vertices = np.stack([RADIUS * np.cos(aa), yy, RADIUS * np.sin(aa)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n_arc), np.arange(n_y), indexing="ij")
    v0 = (i * (n_y + 1) + j).ravel()
    v1, v2, v3 = v0 + n_y + 1, v0 + n_y + 2, v0 + 1
    faces = np.concatenate([np.stack([v0, v1, v2], 1), np.stack([v0, v2, v3], 1)])
    return trimesh.Trimesh(vertices, faces, process=False)


def test_no_lump_passes_through_a_fine_curved_insert_at_30_m_per_s(tmp_path):
    """48 lumps of 20 mm (E = 1 GPa: at 30 m/s the tests' usual 50 MPa rock would overlap
    half its radius, a deep overlap by Hertz) thrown at the insert's concave face at 30 m/s,
    normal to it and at 30 and 60 deg (towards the arc's middle), across its span: every
    centre over the insert stays inside the radius at every millisecond, every lump comes
    back off the liner, and no anomaly is counted."""
    mesh = rolled_insert()
    assert len(mesh.faces) > 20_000
    path = tmp_path / "insert.stl"
    mesh.copy().apply_scale(1000.0).export(path)  # mm, as CAD exports
    r, speed = 0.01, 30.0
    parts = []
    for k in range(48):  # 8 points along the arc x 6 along the axis, 0.1 m apart
        a = np.radians(-10.0 - 70.0 * (k // 6 + 0.5) / 8)  # where on the arc it is aimed
        out = np.array([np.cos(a), 0.0, np.sin(a)])  # radially outward, onto the liner
        along = np.array([-np.sin(a), 0.0, np.cos(a)])  # along the arc
        tilt = np.radians([0.0, 30.0, 60.0][k % 3]) * np.sign(-np.pi / 4 - a)  # to the middle
        v = speed * (np.cos(tilt) * out + np.sin(tilt) * along)
        start = 0.30 * out + np.array([0.0, 0.05 + 0.1 * (k % 6), 0.0])
        parts.append({"position": start.tolist(), "velocity": v.tolist(), "radius": r,
                      "material": "rock"})  # fmt: skip
    wall = {**RIGID, "restitution": 0.5, "friction": 0.5}
    twin = make(
        {
            "gravity": [0, 0, 0],
            "materials": {"rock": {**ROCK, "youngs_modulus": 1e9}, "liner": wall},
            "particles": parts,
            "meshes": [{"name": "insert", "file": str(path), "units": "mm", "material": "liner"}],
            "solver": {"time_step_factor": 0.05, "characteristic_velocity": speed},
            "domain": {"lower": [-1, -1, -1], "upper": [1, 2, 1]},
        }
    )
    came_back = np.zeros(len(parts), bool)
    for _ in range(20):  # 20 ms: each lump reaches the liner within 7 ms and rebounds
        twin.run(0.001)
        p = twin.particles()
        x, y, z = p["position"].T
        radial = np.hypot(x, z)
        over = (x >= 0) & (z <= 0) & (y >= 0) & (y <= LENGTH)  # within the insert's span
        assert np.all(radial[over] < RADIUS), radial[over].max()
        v_out = np.einsum("nd,nd->n", p["velocity"][:, [0, 2]], p["position"][:, [0, 2]])
        came_back[p["id"]] |= v_out < 0
    assert came_back.all()
    a = twin.diagnostics()["anomalies"]
    for key in ("lost_particles", "dropped_wall_contacts", "deep_overlaps", "implausible_impacts"):
        assert a[key] == 0, (key, a)
