"""Impact-energy grid and wall-loading bookkeeping (seed section 4.9).

References: 1/2 m v_n^2 of each impact (known from the launch velocity when nothing else acts),
two independent bookkeepings (cells and triangles) of the same impacts, and the energy a
sliding sphere loses to friction before it rolls, m v0^2 / 7 (rigid-body theory).
"""

import numpy as np
import trimesh

from .helpers import RIGID, ROCK, make

GRID = {
    "impact_grid": {"lower": [-0.25, -0.25, -0.05], "upper": [0.25, 0.25, 0.05], "cell_size": 0.05}
}


def _plate(path, half=250.0):
    v = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]])
    trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False).export(path)
    return str(path)


def _scene(tmp_path, particles, gravity=(0, 0, 0), friction=0.5):
    wall = {**RIGID, "restitution": 0.5, "friction": friction}
    return {
        "gravity": list(gravity),
        "materials": {"rock": {**ROCK, "friction": friction}, "wall": wall},
        "particles": particles,
        "sensors": GRID,
        "meshes": [
            {
                "name": "plate",
                "file": _plate(tmp_path / "p.stl"),
                "units": "mm",
                "material": "wall",
            }
        ],
        "solver": {"time_step_factor": 0.05, "characteristic_velocity": 5.0},
    }


def test_dropped_sphere_deposits_half_m_v2_in_its_cell(tmp_path):
    r, v = 0.01, 3.0
    x0, y0 = 0.0625, -0.0875  # inside cell (6, 3) of the 10 x 10 x 2 grid
    twin = make(
        _scene(
            tmp_path,
            [
                {
                    "position": [x0, y0, r * 1.001],
                    "velocity": [0, 0, -v],
                    "radius": r,
                    "material": "rock",
                }
            ],
        )
    )
    twin.run(0.01)
    out = twin.sensor_window()
    w, shape = out["window"], out["grid_shape"]
    mass = twin.particles()["mass"][0]
    energy = w["impact_energy"].reshape(shape[::-1])  # [z, y, x]
    np.testing.assert_allclose(energy[1, 3, 6], 0.5 * mass * v * v, rtol=1e-4)
    assert w["impact_count"].sum() == 1 and energy.sum() == energy[1, 3, 6]
    # The same impact on the triangle that was hit (x > y: the first triangle).
    np.testing.assert_allclose(w["tri_impact_energy"], [0.5 * mass * v * v, 0.0], rtol=1e-4)
    assert twin.particles()["velocity"][0, 2] > 0  # it rebounded, once


def test_many_impacts_sum_and_both_bookkeepings_agree(tmp_path):
    rng = np.random.default_rng(2)
    r, parts, expected = 0.008, [], 0.0
    xs = np.linspace(-0.2, 0.2, 6)
    for x in xs:
        for y in xs:
            vz = -rng.uniform(1.0, 6.0)
            vt = rng.uniform(-2.0, 2.0, 2)
            parts.append(
                {
                    "position": [x, y, r * 1.001],
                    "velocity": [*vt, vz],
                    "radius": r,
                    "material": "rock",
                }
            )
            expected += 0.5 * (4 / 3 * np.pi * r**3 * ROCK["density"]) * vz**2
    twin = make(_scene(tmp_path, parts))
    twin.run(0.01)
    w = twin.sensor_window()["window"]
    np.testing.assert_allclose(w["impact_energy"].sum(), expected, rtol=1e-4)
    np.testing.assert_allclose(w["tri_impact_energy"].sum(), w["impact_energy"].sum(), rtol=1e-6)
    assert w["impact_count"].sum() == len(parts) == w["tri_impact_count"].sum()
    assert w["outside_count"][0] == 0
    assert np.all(w["tri_erosion"] > 0)


def test_sliding_sphere_shear_work_equals_friction_loss(tmp_path):
    r, v0 = 0.01, 1.0
    part = [
        {
            "position": [-0.1, 0.0, r * 0.9995],
            "velocity": [v0, 0, 0],
            "radius": r,
            "material": "rock",
        }
    ]
    twin = make(_scene(tmp_path, part, gravity=(0, 0, -9.81), friction=0.3))
    twin.run(0.2)  # slides for 2 v0 / (7 mu g) = 0.1 s, then rolls
    p = twin.particles()
    np.testing.assert_allclose(p["velocity"][0, 0], 5 / 7 * v0, rtol=0.01)
    window = twin.sensor_window()
    mass = p["mass"][0]
    np.testing.assert_allclose(window["window"]["shear_work"].sum(), mass * v0**2 / 7, rtol=0.02)
    np.testing.assert_allclose(
        window["cumulative"]["shear_work"].sum(), window["window"]["shear_work"].sum()
    )
    assert twin.sensor_window()["window"]["shear_work"].sum() < 1e-3 * mass * v0**2  # rolling


def test_wear_rates_from_a_sliding_sphere(tmp_path):
    """Archard rate = k W / (H A T) with W the recorded shear work (by hand from the window)."""
    r = 0.01
    part = [
        {
            "position": [-0.1, 0.0, r * 0.9995],
            "velocity": [1.0, 0, 0],
            "radius": r,
            "material": "rock",
        }
    ]
    s = _scene(tmp_path, part, gravity=(0, 0, -9.81), friction=0.3)
    s["materials"]["wall"].update(hardness=2e9, archard_coefficient=1e-4, finnie_coefficient=0)
    twin = make(s)
    twin.run(0.2)
    window = twin.sensor_window()
    rates = twin.wear_rates(window)
    work = window["window"]["tri_shear_work"]
    area = 0.5 * 0.5 * 0.5  # each triangle: half of the 0.5 m square plate
    year = 8760 * 3600
    span = window["end"] - window["start"]
    np.testing.assert_allclose(
        rates["archard"], 1e-4 * work / 2e9 / (area * span) * year * 1e3, rtol=1e-5
    )
    assert rates["archard"].max() > 0 and np.all(rates["finnie"] == 0)


def test_kinetic_energy_profile_along_the_flow(tmp_path):
    """Free fall from rest: at drop height h the kinetic energy is m g h (energy balance)."""
    r, g = 0.005, 9.81
    parts = [
        {"position": [0.3 * k - 0.45, 0.0, 1.0], "radius": r, "material": "rock"} for k in range(4)
    ]
    s = _scene(tmp_path, parts, gravity=(0, 0, -g))
    s.pop("meshes")
    twin = make(s)
    twin.run(0.3)
    prof = twin.kinetic_energy_profile([1, 0, 0], [-0.6, -0.3, 0.0, 0.3, 0.6])
    mass = 4 / 3 * np.pi * r**3 * ROCK["density"]
    drop = 1.0 - twin.particles()["position"][0, 2]
    np.testing.assert_allclose(prof["mean"], mass * g * drop, rtol=1e-3)
    assert list(prof["count"]) == [1, 1, 1, 1]
