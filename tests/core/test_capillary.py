"""Liquid bridges (VERIFICATION.md section 3).

References: Willett et al. 2000 closed form for the force against separation (equal and 3:1
radii), Lian et al. 1993 rupture distance, the contact limit F(0) = 2 pi R gamma cos(theta)
for all three laws, energy bounds for a wet pile and the seed's explosive-rejection case.
"""

import numpy as np
import pytest
import warp as wp

from dem_twin.core.capillary import make_capillary

from .helpers import RIGID, floor, make

GAMMA = 0.0728
HEAVY = 2.0e5  # kg/m^3: the bridge changes the separation rate by a few per cent at most


def _bridge_run(r1, r2, moisture, theta_deg=0.0, steps=6000):
    """Two heavy spheres start just touching and separate at 50 mm/s."""
    mats = {
        "w": {
            "density": HEAVY,
            "youngs_modulus": 1e9,
            "poisson_ratio": 0.25,
            "restitution": 0.5,
            "friction": 0.0,
            "moisture": moisture,
        }
    }
    gap = -1e-7  # slight overlap: the bridge forms at contact
    parts = [
        {
            "position": [-r1 - 0.5 * gap, 0, 0],
            "velocity": [-0.025, 0, 0],
            "radius": r1,
            "material": "w",
        },
        {
            "position": [r2 + 0.5 * gap, 0, 0],
            "velocity": [0.025, 0, 0],
            "radius": r2,
            "material": "w",
        },
    ]
    twin = make(
        {
            "gravity": [0, 0, 0],
            "materials": mats,
            "particles": parts,
            "liquid": {"contact_angle_deg": theta_deg},
            "solver": {"time_step": 2e-6, "sort_interval": 0},
        }
    )
    seps, forces = [], []
    every = 5  # velocity differences over 5 steps: float32 velocities resolve the force
    prev = twin.particles()
    for _ in range(steps // every):
        twin.step(every)
        now = twin.particles()
        o, po = np.argsort(now["id"]), np.argsort(prev["id"])
        x = 0.5 * (now["position"][o] + prev["position"][po])
        dv = now["velocity"][o][1, 0] - prev["velocity"][po][1, 0]
        seps.append(x[1, 0] - x[0, 0] - r1 - r2)
        forces.append(-now["mass"][o][1] * dv / (every * twin.dt))  # attraction > 0
        prev = now
    masses = 4 / 3 * np.pi * np.array([r1, r2]) ** 3 * HEAVY
    w = moisture / 100
    volume = float(np.sum(masses * w / (1 - w) / 1000.0))  # one bridge each: all the liquid
    return np.array(seps), np.array(forces), volume


def _willett(s, volume, r1, r2, theta=0.0):
    r = 2 * r1 * r2 / (r1 + r2)
    big_s = 0.5 * s * np.sqrt(r / volume)
    return 2 * np.pi * r * GAMMA * np.cos(theta) / (1 + 2.1 * big_s + 10 * big_s**2)


@pytest.mark.parametrize("r1, r2", [(0.001, 0.001), (0.003, 0.001)])
def test_bridge_force_follows_willett_and_ruptures_at_lian(r1, r2):
    seps, forces, volume = _bridge_run(r1, r2, moisture=5e-4)
    s_c = volume ** (1 / 3)
    stretched = (seps > 0.02 * s_c) & (seps < 0.95 * s_c)
    assert stretched.sum() > 100
    np.testing.assert_allclose(
        forces[stretched], _willett(seps[stretched], volume, r1, r2), rtol=0.05
    )
    # Rupture: the last separation that still pulls, within one step's travel of s_c.
    pulling = seps[forces > 1e-3 * forces.max()]
    np.testing.assert_allclose(pulling.max(), s_c, rtol=0.01)
    assert np.all(np.abs(forces[seps > 1.05 * s_c]) < 1e-9)


def test_rupture_distance_grows_with_contact_angle():
    theta = 40.0
    seps, forces, volume = _bridge_run(0.001, 0.001, 5e-4, theta_deg=theta)
    s_c = (1 + np.radians(theta) / 2) * volume ** (1 / 3)
    pulling = seps[forces > 1e-3 * forces.max()]
    np.testing.assert_allclose(pulling.max(), s_c, rtol=0.02)


_WILLETT, _RABINOVICH, _TOROIDAL = (make_capillary(k) for k in (1, 2, 3))


@wp.kernel
def _laws(
    s: wp.array(dtype=float),
    volume: float,
    r1: float,
    r2: float,
    out_w: wp.array(dtype=float),
    out_r: wp.array(dtype=float),
    out_t: wp.array(dtype=float),
):
    k = wp.tid()
    out_w[k] = _WILLETT(s[k], volume, r1, r2, 0.0728, 0.0)
    out_r[k] = _RABINOVICH(s[k], volume, r1, r2, 0.0728, 0.0)
    out_t[k] = _TOROIDAL(s[k], volume, r1, r2, 0.0728, 0.0)


def _rabinovich(h, volume, r, theta=0.0):
    root = np.sqrt(1 + 2 * volume / (np.pi * r * h**2))
    d_sp = h / 2 * (-1 + root)
    alpha = np.sqrt(h / r * (-1 + root))
    f0 = 2 * np.pi * r * GAMMA
    return f0 * np.cos(theta) / (1 + h / (2 * d_sp)) + f0 * np.sin(alpha) * np.sin(theta + alpha)


@pytest.mark.parametrize("r1, r2", [(0.001, 0.001), (0.003, 0.001)])
def test_three_laws_agree_at_contact_and_decay(r1, r2):
    volume = 1e-3 * 4 / 3 * np.pi * min(r1, r2) ** 3
    s = np.array([0.0, 0.1, 0.3, 0.6]) * volume ** (1 / 3)
    outs = [wp.zeros(4, dtype=float) for _ in range(3)]
    wp.launch(_laws, dim=4, inputs=[wp.array(s, dtype=float), volume, r1, r2, *outs])
    f_w, f_r, f_t = (o.numpy() for o in outs)
    r = 2 * r1 * r2 / (r1 + r2)
    f0 = 2 * np.pi * r * GAMMA
    np.testing.assert_allclose(f_w[0], f0, rtol=1e-5)
    np.testing.assert_allclose(f_w, _willett(s, volume, r1, r2), rtol=1e-5)
    np.testing.assert_allclose(f_r[1:], _rabinovich(s[1:], volume, r), rtol=1e-4)
    # At contact Rabinovich adds 2 pi R gamma sin^2(alpha) to 2 pi R gamma: a few per cent.
    np.testing.assert_allclose(f_r[0], f0, rtol=0.06)
    for f in (f_w, f_r, f_t):
        assert np.all(np.diff(f) < 0)  # weaker as the bridge stretches
    # The seed's toroidal law: same order as the closed forms at contact (it has no volume
    # conservation and a fixed meniscus radius, hence the loose bound).
    assert 0.5 * f0 < f_t[0] < 1.5 * f0


def _pile(moisture, tension=GAMMA, overlap=0.0, seed=3):
    """About 150 spheres of radius 1.5-2.5 mm scattered above a floor, overlapping each
    other by up to ``overlap`` of their diameters (never the floor)."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-1, 1, (2000, 3)) * [0.015, 0.015, 0.01] + [0, 0, 0.013]
    rad = rng.uniform(0.0015, 0.0025, 2000)
    keep = [0]
    for k in range(1, len(pts)):
        d = np.linalg.norm(pts[keep] - pts[k], axis=1)
        if np.all(d > (rad[keep] + rad[k]) * (1 - overlap)) and len(keep) < 150:
            keep.append(k)
    mats = {
        "ore": {
            "density": 4000.0,
            "youngs_modulus": 5e7,
            "poisson_ratio": 0.25,
            "restitution": 0.3,
            "friction": 0.5,
            "moisture": moisture,
        },
        "wall": {**RIGID, "restitution": 0.3, "friction": 0.5},
    }
    return {
        "gravity": [0, 0, -9.81],
        "materials": mats,
        "planes": [floor()],
        "liquid": {"surface_tension": tension},
        "particles": [
            {"position": pts[k].tolist(), "radius": float(rad[k]), "material": "ore"} for k in keep
        ],
        "solver": {"time_step_factor": 0.1},
    }


def test_wet_pile_settles_without_energy_growth():
    twin = make(_pile(moisture=6.0))
    energies = []
    for _ in range(30):
        twin.run(0.01)
        energies.append(twin.diagnostics()["kinetic_energy"])
    assert max(energies[-10:]) < 0.05 * max(energies)
    assert energies[-1] <= energies[-10] + 1e-9
    assert twin.state.bridges[0].numpy().sum() > 0


def test_explosive_rejection_case_stays_bounded():
    """Seed Figure 115: cohesion exaggerated 1000x, particles starting 10 % overlapped, mixed
    sizes. The force is bounded at contact, so the pile collapses into a clump that comes to
    rest instead of shooting particles apart."""
    s = _pile(moisture=6.0, tension=1000 * GAMMA, overlap=0.1)
    start = np.array([p["position"] for p in s["particles"]])
    twin = make(s)
    energies = []
    for _ in range(30):
        twin.run(0.01)
        energies.append(twin.diagnostics()["kinetic_energy"])
    p = twin.particles()
    assert np.all(np.isfinite(p["position"])) and not twin.faults
    assert energies[-1] < 0.05 * max(energies)
    grown = 0.01  # m: two diameters
    assert np.all(p["position"] >= start.min(axis=0) - grown)
    assert np.all(p["position"] <= start.max(axis=0) + grown)


def test_moisture_change_applies_to_new_material():
    """Wet basis: liquid volume = m w / (1 - w) / rho_water. New material takes the new
    moisture; existing particles keep theirs unless re-wetted."""
    s = _pile(moisture=2.0)
    s["liquid"]["max_moisture"] = 10.0
    twin = make(s)
    active = twin.state.particles.flags.numpy() == 1
    before = twin.state.particles.liquid.numpy().copy()
    twin.set_moisture(8.0)
    assert np.array_equal(twin.state.particles.liquid.numpy(), before)
    mass = 4 / 3 * np.pi * 0.002**3 * 4000.0
    volume = twin.liquid_volume(np.array([0.002]), np.array([0]))[0]
    np.testing.assert_allclose(volume, mass * 0.08 / 0.92 / 1000.0, rtol=1e-9)
    twin.set_moisture(8.0, existing=True)
    after = twin.state.particles.liquid.numpy()
    np.testing.assert_allclose(after[active] / before[active], (8 / 92) / (2 / 98), rtol=1e-5)
    with pytest.raises(ValueError, match="max_moisture"):
        twin.set_moisture(12.0)
