"""Small scenes for single-contact tests (Chung & Ooi 2011 materials).

DEM_TWIN_TEST_DEVICE=cuda runs the core tests on a GPU (the suite runs on CPU in CI).
"""

import os

import numpy as np

import dem_twin

# Chung & Ooi 2011, Table 1: E [Pa], nu, rho [kg/m^3].
CHUNG_OOI = {
    "glass": (4.8e10, 0.20, 2800.0),
    "limestone": (2.0e10, 0.25, 2500.0),
    "al_alloy": (7.0e10, 0.33, 2700.0),
    "mg_alloy": (4.0e10, 0.35, 1800.0),
    "al_oxide": (3.8e11, 0.23, 4000.0),
    "cast_iron": (1.0e11, 0.25, 7000.0),
    "steel": (2.08e11, 0.30, 7850.0),
}
ROCK = {
    "density": 2600.0,
    "youngs_modulus": 5e7,
    "poisson_ratio": 0.25,
    "restitution": 0.5,
    "friction": 0.5,
}
"""A soft rock-like bulk material (E reduced to 50 MPa, as DEM practice does)."""
RIGID = {"density": 1e4, "youngs_modulus": 1e20, "poisson_ratio": 0.0}
"""A wall that does not deform (E* of the pair is the sphere's alone)."""


def material(name, restitution=1.0, friction=0.0, rolling_friction=0.0):
    e, nu, rho = CHUNG_OOI[name]
    return {
        "density": rho,
        "youngs_modulus": e,
        "poisson_ratio": nu,
        "restitution": restitution,
        "friction": friction,
        "rolling_friction": rolling_friction,
    }


def scene(materials, particles, dt, planes=(), gravity=(0.0, 0.0, 0.0), **solver):
    return {
        "gravity": list(gravity),
        "materials": materials,
        "particles": particles,
        "planes": list(planes),
        "solver": {"time_step": dt, "sort_interval": 0, **solver},
    }


def floor(material_name="wall", z=0.0):
    return {"name": "floor", "point": [0, 0, z], "normal": [0, 0, 1], "material": material_name}


def track(twin, steps, every=1):
    """Run ``steps`` steps, returning the particle dicts (sorted by id) after each ``every``."""
    out = []
    for _ in range(steps // every):
        twin.step(every)
        p = twin.particles()
        order = np.argsort(p["id"])
        out.append({k: v[order] for k, v in p.items()})
    return out


DEVICE = os.environ.get("DEM_TWIN_TEST_DEVICE", "cpu")


def make(scene_dict):
    return dem_twin.Twin(scene_dict, device=DEVICE)
