"""Finite cylinders (rolls and head pulleys) at their ends and rims, and a lump wedged between
a pulley and a plate.

References: Hertz's static overlap on a flat end cap; classical scattering by the Hertz
potential about the rim's edge (an elastic, frictionless bounce off the rim); statics of a
sphere between two frictionless surfaces, each load from the force balance and each overlap
from Hertz.
"""

import numpy as np
import pytest

from .helpers import RIGID, make

R = 0.03
LUMP = {
    "density": 2400.0,
    "youngs_modulus": 1e8,
    "poisson_ratio": 0.25,
    "restitution": 1.0,
    "friction": 0.0,
}
STEEL = {**RIGID, "restitution": 1.0, "friction": 0.0}
MASS = 4.0 / 3.0 * np.pi * R**3 * LUMP["density"]
E_STAR = LUMP["youngs_modulus"] / (1.0 - LUMP["poisson_ratio"] ** 2)


def hertz_overlap(force: float) -> float:
    """Static Hertz overlap [m] of the lump on a rigid wall under ``force`` [N]."""
    return (3.0 * force / (4.0 * E_STAR * np.sqrt(R))) ** (2.0 / 3.0)


def _scene(particle, cylinder, gravity=(0, 0, -9.81), planes=(), restitution=1.0):
    """One lump and a roll, elastic unless ``restitution`` says (lump and steel)."""
    return {
        "gravity": list(gravity),
        "materials": {
            "lump": {**LUMP, "restitution": restitution},
            "steel": {**STEEL, "restitution": restitution},
        },
        "particles": [{**particle, "radius": R, "material": "lump"}],
        "cylinders": [{"name": "roll", "material": "steel", **cylinder}],
        "planes": list(planes),
        "domain": {"lower": [-2, -2, -2], "upper": [2, 2, 2]},
        "solver": {"sort_interval": 0, "time_step_factor": 0.05},
    }


UPRIGHT = {"centre": [0, 0, -0.1], "axis": [0, 0, 1], "radius": 0.1, "length": 0.2}
"""A solid roll standing on end: its top cap at z 0, its rim at radius 0.1. (Resting contacts
sit near the origin, where float32 positions resolve the Hertz overlap's last 0.1 %.)"""


def _clean(twin) -> None:
    a = twin.diagnostics()["anomalies"]
    assert a["deep_overlaps"] == a["implausible_impacts"] == a["lost_particles"] == 0, a


def test_rests_on_the_end_cap_as_hertz_says():
    """On the flat end of a roll standing on end, off its axis: the static overlap under
    its weight, as on a plane."""
    twin = make(_scene({"position": [0.04, -0.03, R]}, UPRIGHT, restitution=0.1))
    twin.run(0.4)
    overlap = R - twin.particles()["position"][0, 2]
    np.testing.assert_allclose(overlap, hertz_overlap(MASS * 9.81), rtol=2e-3)
    _clean(twin)


def scattering_angle(b: float, speed: float) -> float:
    """Deflection [rad] of an elastic frictionless sphere off a sharp edge (a point of the
    rim in the plane of motion): classical scattering by the central Hertz potential
    ``V = 8/15 E* sqrt(R) (R - r)^(5/2)`` about the edge, impact parameter ``b`` [m] (Landau
    and Lifshitz, Mechanics, section 18): ``chi = pi - 2 phi0``, ``phi0`` the integral over
    u = 1/r of ``b / sqrt(1 - b^2 u^2 - 2 V / (m v^2))`` up to the turning point."""

    def radial(u):  # the root's argument; zero at the turning point
        with np.errstate(divide="ignore"):
            overlap = np.maximum(R - 1.0 / u, 0.0)
        potential = 8.0 / 15.0 * E_STAR * np.sqrt(R) * overlap**2.5
        return 1.0 - (b * u) ** 2 - 2.0 * potential / (MASS * speed**2)

    lo, hi = 1.0 / R, 2.0 / R
    for _ in range(200):  # bisection for the turning point u_max
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if radial(mid) > 0 else (lo, mid)
    u_max = lo
    # u = u_max (1 - t^2) takes the root's zero out of the integrand.
    t = np.linspace(0.0, 1.0, 400_001)[1:]
    u = u_max * (1.0 - t**2)
    f = b * 2.0 * u_max * t / np.sqrt(np.maximum(radial(u), 1e-300))
    phi0 = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(t))
    return np.pi - 2.0 * phi0


@pytest.mark.parametrize("angle_deg", [30.0, 45.0, 60.0])
def test_bounces_off_the_rim_as_scattering_by_the_edge(angle_deg):
    """Dropped (no gravity, 1 m/s down) onto the rim of a roll standing on end, so that the
    contact normal at first touch is ``angle_deg`` from the axis: elastic and frictionless,
    it leaves at its speed, deflected by the edge's scattering angle (about the reflection in
    the first normal, pi - 2 angle, less the turn the normal makes during the contact)."""
    a = np.radians(angle_deg)
    n = np.array([np.sin(a), 0.0, np.cos(a)])
    rim = np.array([0.1, 0.0, 0.0])
    touch = rim + R * n
    v = np.array([0.0, 0.0, -1.0])
    start = touch - v * 0.01  # 10 ms of flight before it touches
    twin = make(_scene({"position": start.tolist(), "velocity": v.tolist()}, UPRIGHT, (0, 0, 0)))
    twin.run(0.03)
    chi = scattering_angle(R * np.sin(a), 1.0)
    expected = np.array([np.sin(chi), 0.0, -np.cos(chi)])  # away from the edge, in x-z
    np.testing.assert_allclose(twin.particles()["velocity"][0], expected, atol=2e-3)
    _clean(twin)


@pytest.mark.parametrize("rpm", [0.0, 60.0])
def test_lump_wedged_between_pulley_and_plate(rpm):
    """A lump slides down a 20 deg plate into the nip under a head pulley (axis y, radius
    0.25 m), whose gap to the plate is 1.5 lump radii: it stops wedged, each surface taking
    the load statics gives it (frictionless, so the pulley's turning does not matter), each
    overlap Hertz's for that load. No anomaly: the pinch is not taken for a crossing."""
    beta = np.radians(20.0)
    n_plate = np.array([np.sin(beta), 0.0, np.cos(beta)])  # plane through the origin
    radius = 0.25
    gap = 1.5 * R
    down_slope = np.array([np.cos(beta), 0.0, -np.sin(beta)])
    centre = n_plate * (gap + radius)  # the nip at the origin
    cylinder = {"centre": centre.tolist(), "axis": [0, 1, 0], "radius": radius, "length": 0.6,
                "rpm": rpm}  # fmt: skip
    plate = {"name": "plate", "material": "steel", "point": [0, 0, 0], "normal": n_plate.tolist()}
    start = n_plate * R * 1.0001 - 0.15 * down_slope
    scene = _scene({"position": start.tolist()}, cylinder, planes=[plate], restitution=0.1)
    twin = make(scene)
    twin.run(1.5)
    x = twin.particles()["position"][0]
    assert np.linalg.norm(twin.particles()["velocity"][0]) < 1e-3  # at rest, wedged
    # Touching both surfaces: the centre R from the plane and R + radius from the axis.
    s = np.linspace(-0.15, 0.0, 150001)
    on_plane = n_plate * R + s[:, None] * down_slope
    k = np.argmin(np.abs(np.linalg.norm(on_plane - centre, axis=1) - (R + radius)))
    touch = on_plane[k]
    n_pulley = (touch - centre) / np.linalg.norm(touch - centre)
    # Statics: F_plate n_plate + F_pulley n_pulley + m g = 0 (x and z components).
    loads = np.linalg.solve(
        np.array([[n_plate[0], n_pulley[0]], [n_plate[2], n_pulley[2]]]),
        np.array([0.0, MASS * 9.81]),
    )
    assert np.all(loads > 0)
    overlaps = [R - x @ n_plate, R + radius - np.linalg.norm((x - centre)[[0, 2]])]
    np.testing.assert_allclose(overlaps, [hertz_overlap(f) for f in loads], rtol=0.02)
    _clean(twin)
