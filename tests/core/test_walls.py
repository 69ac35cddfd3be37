"""Walls: mesh edges and vertices, thin single-sided walls at 30 m/s, drums, belts, motion.

References: an analytic plane (a tessellated floor must give the same trajectory: no bump at
edges, no double push at shared vertices); geometry (a particle shot at a wall ends on the side
it came from); no-slip kinematics (a contact point that stops slipping moves with the surface).
"""

import numpy as np
import pytest
import trimesh

from .helpers import RIGID, make

LIME = {
    "density": 2600.0,
    "youngs_modulus": 5e7,
    "poisson_ratio": 0.25,
    "restitution": 0.5,
    "friction": 0.0,
}
STEEL = {**RIGID, "restitution": 0.5, "friction": 0.0}


def _grid_floor(path, size=0.4, cells=8, z=0.0):
    """A flat square of cells x cells squares, each split into two triangles [mm]."""
    xs = np.linspace(-size / 2, size / 2, cells + 1) * 1000.0
    vx, vy = np.meshgrid(xs, xs, indexing="ij")
    vertices = np.stack([vx.ravel(), vy.ravel(), np.full(vx.size, z * 1000.0)], axis=1)
    faces = []
    for i in range(cells):
        for j in range(cells):
            a, b = i * (cells + 1) + j, (i + 1) * (cells + 1) + j
            faces += [[a, b, b + 1], [a, b + 1, a + 1]]
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    return str(path)


def _scene(particles, walls, gravity=(0, 0, -9.81), **solver):
    return {
        "gravity": list(gravity),
        "materials": {"lime": dict(LIME), "steel": dict(STEEL)},
        "particles": particles,
        **walls,
        "solver": {"sort_interval": 0, "time_step_factor": 0.1, **solver},
    }


def _slide(walls, r=0.01, steps=8000):
    # Diagonal path through shared vertices (x = y) of the grid; no friction: pure sliding.
    part = {
        "position": [-0.15, -0.15, r * 0.999],
        "velocity": [0.5, 0.5, 0],
        "radius": r,
        "material": "lime",
    }
    twin = make(_scene([part], walls))
    z = []
    for _ in range(steps // 20):
        twin.step(20)
        z.append(twin.particles()["position"][0, 2])
    return np.array(z), twin


def test_sliding_across_edges_and_vertices_matches_plane(tmp_path):
    mesh = {
        "meshes": [
            {
                "name": "floor",
                "file": _grid_floor(tmp_path / "floor.stl"),
                "units": "mm",
                "material": "steel",
            }
        ]
    }
    plane = {
        "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel"}]
    }
    z_mesh, twin = _slide(mesh)
    z_plane, _ = _slide(plane)
    assert twin.particles()["position"][0, 0] > 0.05  # crossed several cells and the centre
    static_overlap = 0.01 - z_plane[-1]
    assert static_overlap > 0
    np.testing.assert_allclose(z_mesh, z_plane, atol=1e-3 * static_overlap)


def test_resting_on_shared_vertex_not_pushed_twice(tmp_path):
    """Centred on a vertex shared by six triangles: same equilibrium as on a plane."""
    r = 0.01
    part = [{"position": [0.0, 0.0, r], "radius": r, "material": "lime"}]
    mesh = {
        "meshes": [
            {
                "name": "floor",
                "file": _grid_floor(tmp_path / "f.stl", cells=4),
                "units": "mm",
                "material": "steel",
            }
        ]
    }
    plane = {
        "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel"}]
    }
    ends = []
    for walls in (mesh, plane):
        twin = make(_scene(part, walls, time_step_factor=0.1))
        twin.run(0.3)
        ends.append(twin.particles()["position"][0, 2])
    np.testing.assert_allclose(r - ends[0], r - ends[1], rtol=1e-3)


def _plate(path):
    """A 0.2 m square plate at z = 0 of four triangles sharing the centre vertex [mm]."""
    v = np.array([[-100, -100, 0], [100, -100, 0], [100, 100, 0], [-100, 100, 0], [0, 0, 0]])
    faces = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    trimesh.Trimesh(v, faces, process=False).export(path)
    return str(path)


@pytest.mark.parametrize("youngs_modulus", [5e7, 5e6])
def test_30_m_per_s_impacts_on_thin_wall_do_not_escape(tmp_path, youngs_modulus):
    """30 m/s shots from both sides at a zero-thickness plate: at the centre vertex, on the
    shared edges and on faces, at 0-70 deg. With E = 5 MPa the overlap exceeds the radius."""
    r = 0.005
    parts, side = [], []
    targets = [(0, 0), (0.03, 0.03), (0.04, 0.0), (-0.05, 0.02)]  # vertex, edge, edge, face
    for sgn in (1, -1):
        for tx, ty in targets:
            for angle in (0, 30, 50, 70):
                a = np.radians(angle)
                v = 30.0 * np.array([np.sin(a), 0.0, -sgn * np.cos(a)])
                start = np.array([tx, ty, 0.0]) - v / 30.0 * 1.5 * r
                parts.append(
                    {
                        "position": start.tolist(),
                        "velocity": v.tolist(),
                        "radius": r,
                        "material": "lime",
                    }
                )
                side.append(sgn)
    walls = {
        "meshes": [
            {
                "name": "plate",
                "file": _plate(tmp_path / "plate.stl"),
                "units": "mm",
                "material": "steel",
            }
        ]
    }
    lime = dict(LIME, youngs_modulus=youngs_modulus)
    s = _scene([], walls, gravity=(0, 0, 0), characteristic_velocity=30.0)
    s["materials"]["lime"] = lime
    ends = []
    for p, sgn in zip(parts, side, strict=True):  # one shot per run: no particle collisions
        twin = make({**s, "particles": [p]})
        twin.run(0.004)
        ends.append(twin.particles()["position"][0, 2] * sgn)
    assert min(ends) > 0.0, f"{sum(e <= 0 for e in ends)} of {len(ends)} escaped"


def _on_a_cylinder(part, axis, radius, rpm, inside, length):
    """A twin of one sphere ``part`` and a cylinder about ``axis`` through the origin turning
    at ``rpm`` (``inside``: a drum; else a solid roll), friction 0.5."""
    cylinder = {
        "name": "cylinder",
        "centre": [0, 0, 0],
        "axis": axis,
        "radius": radius,
        "length": length,
        "inside": inside,
        "rpm": rpm,
        "material": "steel",
    }
    s = _scene([part], {"cylinders": [cylinder]})
    s["materials"]["lime"]["friction"] = 0.5
    s["materials"]["steel"]["friction"] = 0.5
    return make(s)


def _contact_point_velocity(twin, axis, inside):
    """(velocity [m/s] of the sphere's contact point with the cylinder, measured from its
    motion: v + w x (contact - centre); the unit tangent along which a surface turning
    positively about ``axis`` moves there; the sphere's distance [m] from the axis)."""
    p = twin.particles()
    x, v, w, r = p["position"][0], p["velocity"][0], p["angular_velocity"][0], p["radius"][0]
    a = np.asarray(axis, float)
    radial = x - a * (x @ a)
    out = radial / np.linalg.norm(radial)  # from the axis to the sphere
    v_cp = v + np.cross(w, (r if inside else -r) * out)
    return v_cp, np.cross(a, out), np.linalg.norm(radial)


def test_drum_surface_speed_delivered():
    """A sphere at the bottom of a drum turning at 47.75 rpm ends rolling without slip on its
    surface: its contact point moves at the surface speed, 2 pi x 47.75 / 60 s x 0.2 m =
    1.000 m/s, along the surface (reference: no-slip kinematics)."""
    r, radius, rpm = 0.01, 0.2, 47.7465  # rpm: 1 m/s / 0.2 m = 5 rad/s, x 60 / (2 pi)
    surface_speed = 1.000  # m/s, as above
    part = {"position": [0, 0, -(radius - r) * 0.9999], "radius": r, "material": "lime"}
    twin = _on_a_cylinder(part, [1, 0, 0], radius, rpm, True, 0.2)
    twin.run(0.6)
    measured = []
    for _ in range(20):
        twin.step(10)
        v_cp, tangent, _ = _contact_point_velocity(twin, [1, 0, 0], True)
        measured.append(v_cp - surface_speed * tangent)
    assert np.mean(np.linalg.norm(measured, axis=1)) < 0.02 * surface_speed


def test_belt_speed_change_takes_effect():
    """A sphere on a belt ends with its contact point moving at belt speed; changing the
    speed mid-run moves it to the new speed."""
    r = 0.01
    walls = {
        "belts": [
            {
                "name": "belt",
                "centre": [0, 0, 0],
                "direction": [1, 0, 0],
                "length": 20.0,
                "width": 1.0,
                "speed": 2.0,
                "material": "steel",
            }
        ]
    }
    part = [{"position": [-5.0, 0, r * 0.9995], "radius": r, "material": "lime"}]
    s = _scene(part, walls)
    s["materials"]["lime"]["friction"] = 0.6
    s["materials"]["steel"]["friction"] = 0.6
    twin = make(s)
    for speed in (2.0, -1.0):
        twin.set_belt_speed(speed)
        twin.run(0.5)
        p = twin.particles()
        v, w = p["velocity"][0], p["angular_velocity"][0]
        v_cp = v[0] - r * w[1]
        np.testing.assert_allclose(v_cp, speed, rtol=0.02)


def test_moving_mesh_lifts_sphere(tmp_path):
    """A plate moving up at 0.2 m/s carries a resting sphere with it (rigid mesh motion)."""
    r = 0.01
    walls = {
        "meshes": [
            {
                "name": "lift",
                "file": _plate(tmp_path / "lift.stl"),
                "units": "mm",
                "material": "steel",
                "motion": {"velocity": [0, 0, 0.2]},
            }
        ]
    }
    part = [{"position": [0.02, 0.01, r * 0.999], "radius": r, "material": "lime"}]
    twin = make(_scene(part, walls))
    twin.run(0.5)
    p = twin.particles()
    np.testing.assert_allclose(p["velocity"][0, 2], 0.2, rtol=0.02)
    np.testing.assert_allclose(p["position"][0, 2], r + 0.2 * twin.time, atol=0.2 * r)


def test_new_edge_contact_does_not_inherit_another_plates_side(tmp_path):
    """A sphere resting against a side plate (gravity towards it) sinks onto the free edge of
    a second plate of the same mesh, 18 mm out from the side plate: the edge's contact normal
    is 37 deg off the side plate's, reversed. The side memory belongs to the side plate's
    contact; the edge is a new contact, touched from where the sphere is. (Inheriting it was
    taken for a crossing: false overlap of 2 radii, the sphere thrown off at 100 m/s; in the
    633 chute, lumps at 40 m/s.) Reference: geometry, the overlaps the sphere really has."""
    r = 0.01
    side = [(-0.2, 0, -0.2), (0.2, 0, -0.2), (0.2, 0, 0.2), (-0.2, 0, 0.2)]  # plane y = 0
    fin = [(-0.2, 0.018, 0), (0.2, 0.018, 0), (0.2, 0.3, 0), (-0.2, 0.3, 0)]  # z = 0, y > 18 mm
    v = np.array(side + fin, float) * 1000.0
    trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]], process=False).export(
        tmp_path / "walls.stl"
    )
    mesh = {"name": "walls", "file": str(tmp_path / "walls.stl"), "units": "mm"}
    part = {"position": [0.0, 0.00999, 0.02], "velocity": [0, 0, -0.3], "radius": r}
    s = _scene([{**part, "material": "lime"}], {"meshes": [{**mesh, "material": "steel"}]})
    twin = make({**s, "gravity": [0.0, -9.81, 0.0]})
    for _ in range(30):
        twin.run(0.002)
        x = twin.particles()["position"][0]
        # The real overlaps, with the side plate (y = 0) and with the fin's edge:
        true = max(r - x[1], r - float(np.hypot(x[1] - 0.018, x[2])), 0.0)
        reported = twin.diagnostics()["max_overlap_ratio"]
        assert reported < 2.0 * true / r + 0.05, (twin.time, reported, true / r)
    assert np.linalg.norm(twin.particles()["velocity"][0]) < 0.5  # no energy from nowhere


def _hertz_static_overlap(r, material, g=9.81):
    """Overlap [m] at which a sphere of radius ``r`` [m] rests on a rigid wall under gravity
    ``g`` [m/s^2]: Hertz's 4/3 E* sqrt(r) delta^(3/2) = m g, so delta = (3 m g / (4 E*
    sqrt(r)))^(2/3), E* = E / (1 - nu^2) (the wall's share is nil). For lime of r = 10 mm:
    m = 2600 x 4/3 pi 0.01^3 = 10.9 g, E* = 5e7 / (1 - 0.25^2) = 53.3 MPa: 6.09 um."""
    mass = material["density"] * 4.0 / 3.0 * np.pi * r**3
    e_star = material["youngs_modulus"] / (1.0 - material["poisson_ratio"] ** 2)
    return (3.0 * mass * g / (4.0 * e_star * np.sqrt(r))) ** (2.0 / 3.0)


def test_inverted_and_non_manifold_meshes_need_no_repair(tmp_path):
    """A floor whose two triangles face opposite ways, with a fin on their shared diagonal
    (an edge of three faces: non-manifold), loads as it is: the wall model assumes no inside
    or outside and takes the side from contact history. Spheres dropped on either triangle
    come to rest where they rest on a plane, and one dropped onto the fin's apex balances on
    it. Each rests on a single contact sunk by the Hertz static overlap, not more."""
    v = np.array([[-100, -100, 0], [100, -100, 0], [100, 100, 0], [-100, 100, 0], [0, 0, 60]])
    faces = [[0, 1, 2], [0, 3, 2], [0, 2, 4]]  # the second face is wound the other way
    path = tmp_path / "odd.stl"
    trimesh.Trimesh(v.astype(float), faces, process=False).export(path)
    mesh = {"meshes": [{"name": "odd", "file": str(path), "units": "mm", "material": "steel"}]}
    plane = {
        "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "steel"}]
    }
    r = 0.01
    drops = [(0.05, -0.05), (-0.05, 0.05)]  # one on each triangle, away from the fin
    parts = [{"position": [x, y, 0.05], "radius": r, "material": "lime"} for x, y in drops]
    ends = []
    for walls in (mesh, plane):
        twin = make(_scene(parts, walls))
        twin.run(0.5)
        ends.append(np.sort(twin.particles()["position"][:, 2]))
    np.testing.assert_allclose(ends[0], ends[1], rtol=1e-4)
    overlap = _hertz_static_overlap(r, LIME)
    assert overlap == pytest.approx(6.09e-6, rel=1e-3)  # 0.06 % of r
    # 1 %: settled to 0.02 % by 0.5 s. Sunk 10 % of r is 160 times too deep; pushed by both
    # faces at a shared edge, the overlap would be 2^(-2/3) = 0.63 of it.
    np.testing.assert_allclose(r - ends[0], overlap, rtol=0.01)
    fin = [{"position": [0.0, 0.0, 0.09], "radius": r, "material": "lime"}]  # onto the apex
    twin = make(_scene(fin, mesh))
    twin.run(0.5)
    x = twin.particles()["position"][0]
    np.testing.assert_array_equal(x[:2], 0.0)  # a vertical push only: balanced on the apex
    np.testing.assert_allclose(0.06 + r - x[2], overlap, rtol=0.01)  # the apex at z = 60 mm


def test_roll_feeder_roll_at_10_rpm_delivers_its_surface_speed():
    """The roll feeder's roll (1.2 m diameter, a solid roll outside which material moves) at
    its 10 rpm maximum: a parcel set on its top is dragged along, stops slipping, and its
    contact point, measured from the parcel's own motion (v + w x r), then moves with the
    roll's surface, 2 pi x 10 / 60 s x 0.6 m = 0.6283 m/s, along the surface, until it leaves
    the roll. Reference: no-slip kinematics, with the scene's rpm and radius."""
    radius, rpm, r = 0.6, 10.0, 0.0125
    surface_speed = 0.6283  # m/s, as above
    part = {"position": [0, 0, (radius + r) * 0.99999], "radius": r, "material": "lime"}
    twin = _on_a_cylinder(part, [0, 1, 0], radius, rpm, False, 0.5)
    twin.run(0.15)  # the slip phase: friction brings the parcel up to speed
    along, across = [], []
    for _ in range(20):
        twin.step(200)
        v_cp, tangent, distance = _contact_point_velocity(twin, [0, 1, 0], False)
        if distance > radius + r:  # left the roll
            break
        along.append(v_cp @ tangent)
        across.append(np.linalg.norm(v_cp - (v_cp @ tangent) * tangent))
    assert len(along) >= 5
    # 0.5 %: the tangential spring's creep, 0.03 % here (and the literal's rounding, 0.003 %);
    # 1 rpm off, or the radius taken as the diameter, is 10 % or 100 %.
    np.testing.assert_allclose(along, surface_speed, rtol=0.005)
    assert np.max(across) < 0.005 * surface_speed
