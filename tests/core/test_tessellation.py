"""Walls that hold on real CAD: the demo chute cut from 16 into up to 16,384 triangles, and a
curved spoon of 37,000, with wet lime (whose liquid bridges reach past dozens of triangles).

References: mass balance (every particle fed is in the chute or has left through the outlet);
seed noise (a tessellation changes the flow no more than another feed seed does: a one-way
analysis of variance over tessellations and seeds, and map distances across tessellations
against those between seeds); the spoon's geometry (a stream that slides round a quarter
circle leaves along its tangent, and no faster than its fall allows).
"""

import itertools
import time
from pathlib import Path

import numpy as np
import trimesh
import yaml

from dem_twin.core.patches import locate

from .helpers import make

SCENE = Path(__file__).resolve().parents[2] / "config" / "scenes" / "demo_transfer.yaml"
DEMO_MESH = SCENE.parents[2] / "meshes" / "demo_chute.stl"


def _demo(mesh_file: Path, seed: int) -> dict:
    """The demo transfer with its chute mesh replaced and an outlet just downstream of the
    chute's exit, so that the material the chute delivers counts within a short run."""
    data = yaml.safe_load(SCENE.read_text())
    data["meshes"][0]["file"] = str(mesh_file)
    data["feeders"][0]["seed"] = seed
    data["outlets"] = [{"name": "exit", "lower": [-0.6, 0.6, -2.2], "upper": [0.8, 3.5, -1.0]}]
    return data


def _anomalies_none(twin) -> dict:
    d = twin.diagnostics()
    a = d["anomalies"]
    for key in ("lost_particles", "dropped_wall_contacts", "deep_overlaps", "implausible_impacts"):
        assert a[key] == 0, (key, a)
    assert a["non_finite_events"] == 0 and a["lost_kg"] == 0.0, a
    held = d["particle_mass"] + sum(d["outlet_mass"].values())
    np.testing.assert_allclose(held, d["inserted_mass"], rtol=1e-5)
    return d


F_CRITICAL_3_4 = 16.69
"""Upper 1 % point of the F distribution with 3 and 4 degrees of freedom (statistical tables):
four tessellations, two seeds each."""


def _f_ratio(values: np.ndarray) -> float:
    """One-way analysis of variance: the between-group over the within-group mean square of
    ``values`` [group, replicate]."""
    groups, replicates = values.shape
    means = values.mean(axis=1)
    between = replicates * np.sum((means - values.mean()) ** 2) / (groups - 1)
    within = np.sum((values - means[:, None]) ** 2) / (groups * (replicates - 1))
    return between / within


def _map_distance(a: np.ndarray, b: np.ndarray) -> float:
    """L1 distance of two impact-energy maps over their mean total."""
    return float(np.abs(a - b).sum() / (0.5 * (a.sum() + b.sum())))


def test_demo_chute_at_four_tessellations_holds_and_agrees_within_seed_noise(tmp_path):
    """The demo chute (16 triangles) subdivided to 256, 4,096 and 16,384 (edges of 25 mm,
    ordinary for CAD; a valid mesh, no T-junctions), two feed seeds each, 1.4 s of wet lime
    at 200 t/h: every particle held, no anomaly; the chute's and the receiving belt's impact
    energy and the mass delivered vary with the tessellation no more than with the seed (F
    below its 1 % point), and maps from different tessellations, on the impact grid and on
    the 50 mm wall patches alike, lie no farther apart than maps from different seeds (within
    30 %)."""
    source = trimesh.load_mesh(DEMO_MESH, process=False)
    levels = {16: 0, 256: 2, 4096: 4, 16384: 5}
    figures, maps, patch_maps, walls_s = [], {}, {}, {}
    for triangles, subdivisions in levels.items():
        mesh = source.copy()
        for _ in range(subdivisions):
            mesh = mesh.subdivide()
        assert len(mesh.faces) == triangles
        path = tmp_path / f"chute_{triangles}.stl"
        mesh.export(path)
        row = []
        for seed in (1, 2):
            twin = make(_demo(path, seed))
            start = time.perf_counter()
            twin.run(1.4)
            walls_s[triangles] = walls_s.get(triangles, 0.0) + time.perf_counter() - start
            d = _anomalies_none(twin)
            cumulative = twin.sensor_window()["cumulative"]
            walls = [w.name for w in twin.scene.walls]
            energy = cumulative["wall_impact_energy"]
            row.append(
                [
                    energy[walls.index("chute")],
                    energy[walls.index("receiving_belt")],
                    d["outlet_mass"]["exit"],
                ]
            )
            maps[(triangles, seed)] = cumulative["impact_energy"]
            lay = twin.model.patch_layout
            patch_maps[(triangles, seed)] = (lay, cumulative["patch_impact_energy"] / lay.area)
        figures.append(row)
    figures = np.array(figures)  # [tessellation, seed, figure]
    within = [_map_distance(maps[(t, 1)], maps[(t, 2)]) for t in levels]
    across = [
        _map_distance(maps[(a, 1)], maps[(b, 2)]) for a, b in itertools.permutations(levels, 2)
    ]
    # The patch maps (J/m^2 per 50 mm patch), each read at the coarsest chute's patches.
    base = patch_maps[(16, 1)][0]

    def on_base(key):
        lay, values = patch_maps[key]
        return values[locate(lay, base.centre, base.normal, base.wall)]

    patch_within = [_map_distance(on_base((t, 1)), on_base((t, 2))) for t in levels]
    patch_across = [_map_distance(on_base((a, 1)), on_base((b, 2)))
                    for a, b in itertools.permutations(levels, 2)]  # fmt: skip
    names = ("chute impact energy [J]", "belt impact energy [J]", "mass delivered [kg]")
    ratios = [_f_ratio(figures[:, :, k]) for k in range(3)]
    for k, name in enumerate(names):
        row = ", ".join(f"{t}: {figures[j, 0, k]:.1f}/{figures[j, 1, k]:.1f}"
                        for j, t in enumerate(levels))  # fmt: skip
        print(f"RELIABILITY tessellation: {name} (seed 1/2) {row}; F {ratios[k]:.2f}")
    print(f"RELIABILITY tessellation: map L1 across tessellations {np.mean(across):.3f}, "
          f"between seeds {np.mean(within):.3f}; wall time of a run (mean of two) "
          + ", ".join(f"{t}: {w / 2:.1f} s" for t, w in walls_s.items()))  # fmt: skip
    assert np.all(figures[:, :, 2] > 1.0)  # the chute delivers within the run
    for k, name in enumerate(names):
        assert ratios[k] < F_CRITICAL_3_4, (name, figures[:, :, k])
    assert np.mean(across) < 1.3 * np.mean(within), (across, within)
    print(f"RELIABILITY tessellation: patch map L1 across tessellations "
          f"{np.mean(patch_across):.3f}, between seeds {np.mean(patch_within):.3f}")  # fmt: skip
    assert all(patch_maps[(t, 1)][0].count == base.count for t in levels)
    assert np.mean(patch_across) < 1.3 * np.mean(patch_within), (patch_across, patch_within)


def _sheet(profile_xz: np.ndarray, half_width: float, spacing: float) -> trimesh.Trimesh:
    """A plate bent along a polyline in the x-z plane [m], across y = +-half_width, cut into
    squares of about ``spacing`` [m], each halved."""
    cells = int(np.ceil(2 * half_width / spacing))
    ys = np.linspace(-half_width, half_width, cells + 1)
    vertices = np.array([[x, y, z] for x, z in profile_xz for y in ys])
    m = cells + 1
    faces = []
    for i in range(len(profile_xz) - 1):
        for j in range(cells):
            a, b = i * m + j, (i + 1) * m + j
            faces += [[a, b, b + 1], [a, b + 1, a + 1]]
    return trimesh.Trimesh(vertices, faces, process=False)


def _fan(points_xz, y: float) -> trimesh.Trimesh:
    """A flat convex side plate at ``y`` with the outline ``points_xz`` [m]."""
    v = np.array([[x, y, z] for x, z in points_xz])
    return trimesh.Trimesh(v, [[0, k, k + 1] for k in range(1, len(v) - 1)], process=False)


SPOON_RADIUS = 1.5
SPOON_CENTRE = (-0.5, -0.6)
"""[m], x-z: the spoon is the quarter circle below and in front of this point."""


def spoon_chute(spacing: float = 0.015) -> trimesh.Trimesh:
    """A hood and a curved spoon [m], z up, the feed arriving along +x at z 0: the hood's front
    plate at x 1.0 (z 0.5 down to -0.6) runs on, tangent, into a quarter circle of 1.5 m radius
    that turns the stream to leave along -x at z -2.1; cover plate at z 0.5, side plates at
    y +-0.6, skirts along the receiving belt. Front plate and spoon are cut into squares of
    ``spacing`` (15 mm: 37,000 triangles)."""
    cx, cz = SPOON_CENTRE
    front_n = int(np.ceil(1.1 / spacing))
    front = np.stack([np.full(front_n + 1, 1.0), np.linspace(0.5, -0.6, front_n + 1)], axis=1)
    arc_n = int(np.ceil(np.pi / 2 * SPOON_RADIUS / spacing))
    a = np.linspace(0.0, -np.pi / 2, arc_n + 1)[1:]
    arc = np.stack([cx + SPOON_RADIUS * np.cos(a), cz + SPOON_RADIUS * np.sin(a)], axis=1)
    w = 0.6
    outline = [(-0.5, 0.5), (1.0, 0.5), (1.0, -0.6), *map(tuple, arc)]
    cover = [[-0.5, -w, 0.5], [1.0, -w, 0.5], [1.0, w, 0.5], [-0.5, w, 0.5]]
    parts = [
        _sheet(np.concatenate([front, arc]), w, spacing),
        _fan(outline, -w),
        _fan(outline, w),
        trimesh.Trimesh(cover, [[0, 1, 2], [0, 2, 3]], process=False),
    ]
    for y in (-w, w):
        skirt = [[-3.5, y, -2.16], [0.5, y, -2.16], [0.5, y, -1.86], [-3.5, y, -1.86]]
        parts.append(trimesh.Trimesh(skirt, [[0, 1, 2], [0, 2, 3]], process=False))
    return trimesh.util.concatenate(parts)


def _spoon_scene(mesh_file: Path) -> dict:
    """The demo's wet lime (4 wt %) at 500 t/h off a 3.5 m/s belt into the spoon chute."""
    data = yaml.safe_load(SCENE.read_text())
    data.update(name="spoon_chute", particles=[])
    data["meshes"][0]["file"] = str(mesh_file)
    rubber = {"material": "rubber", "width_axis": [0, 1, 0]}
    data["belts"] = [
        {"name": "feed_belt", **rubber, "centre": [-1.0, 0, 0], "direction": [1, 0, 0],
         "length": 2.0, "width": 1.0, "speed": 3.5},
        {"name": "receiving_belt", **rubber, "centre": [-1.5, 0, -2.16],
         "direction": [-1, 0, 0], "length": 4.0, "width": 1.2, "speed": 3.0},
    ]  # fmt: skip
    data["cylinders"][0].update(centre=[0.0, 0.0, -0.3], radius=0.3, length=1.1)
    data["feeders"][0].update(mass_flow=500.0)
    data["feeders"][0]["region"] = {"lower": [-0.9, -0.35, 0.04], "upper": [-0.3, 0.35, 0.25]}
    data["outlets"] = [{"name": "belt_end", "lower": [-3.6, -1, -2.6], "upper": [-2.8, 1, -1.0]}]
    data["sensors"] = {
        "impact_grid": {"lower": [-0.7, -0.7, -2.3], "upper": [1.2, 0.7, 0.6], "cell_size": 0.1}
    }
    data["solver"]["particle_capacity"] = 4000
    return data


def test_curved_spoon_of_37k_triangles_holds_a_500_t_per_h_stream(tmp_path):
    """Wet lime at 500 t/h thrown at the hood's front plate and turned by a 1.5 m spoon cut
    into 37,000 triangles (in mm, as CAD exports): every particle held, no anomaly, the
    impacts recorded on the chute, and the stream in the spoon's last 30 deg moving along -x
    (within 60 deg of the tangent at its foot) no faster than its fall allows,
    sqrt(v0^2 + 2 g h)."""
    mesh = spoon_chute()
    assert len(mesh.faces) > 30_000
    mesh.apply_scale(1000.0)
    path = tmp_path / "spoon.stl"
    mesh.export(path)
    twin = make(_spoon_scene(path))
    twin.run(1.0)
    d = _anomalies_none(twin)
    assert d["inserted_mass"] > 130.0  # 500 t/h for 1 s, less the belt's travel to the lip
    walls = [w.name for w in twin.scene.walls]
    chute = twin.sensor_window()["cumulative"]["wall_impact_energy"][walls.index("chute")]
    assert chute > 50.0  # J: the stream strikes the front plate (it was 0 with leaks)
    p = twin.particles()
    cz = SPOON_CENTRE[1]
    foot = p["position"][:, 2] < cz - SPOON_RADIUS + 0.2  # the spoon's last 30 deg and on
    assert foot.sum() >= 20
    v = p["velocity"][foot]
    fall = np.sqrt(3.5**2 + 2 * 9.81 * (0.3 - (cz - SPOON_RADIUS)))
    a = d["anomalies"]
    print(
        f"RELIABILITY spoon: {len(mesh.faces)} triangles, fed {d['inserted_mass']:.1f} kg, "
        f"lost {a['lost_kg']:.1f} kg, chute impact energy {chute:.1f} J, largest overlap "
        f"{a['max_overlap_ratio']:.3f} r, {foot.sum()} particles in the spoon's foot at "
        f"{np.mean(np.linalg.norm(v, axis=1)):.2f} m/s (bound {fall:.2f}), mean vx "
        f"{np.mean(v[:, 0]):.2f} m/s"
    )
    assert np.mean(v[:, 0]) < -0.5 * np.mean(np.linalg.norm(v, axis=1))
    assert np.all(np.linalg.norm(v, axis=1) < fall)
