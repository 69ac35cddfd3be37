"""Twins as worlds of one solver (``Worlds``): the demo chute as built and as another design,
each under live inputs of its own, with its feeders running; each world's outputs equal its
scene run alone, bit for bit on the CPU."""

import copy
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

import dem_twin
from dem_twin.worlds import Worlds, WorldsError

DEVICE = os.environ.get("DEM_TWIN_TEST_DEVICE", "cpu")
DEMO = Path(dem_twin.__file__).parent.parent / "config" / "scenes" / "demo_transfer.yaml"


def _designs() -> list[dict]:
    """The demo chute as built, and with its receiving belt 0.15 m lower and 0.1 m along."""
    base = yaml.safe_load(DEMO.read_text())
    for mesh in base["meshes"]:
        mesh["file"] = str((DEMO.parent / mesh["file"]).resolve())
    other = copy.deepcopy(base)
    other["name"] = "demo_lower_belt"
    belt = next(b for b in other["belts"] if b["name"] == "receiving_belt")
    belt["centre"] = [belt["centre"][0], belt["centre"][1] + 0.1, belt["centre"][2] - 0.15]
    return [base, other]


def _inputs(twin, world: int) -> None:
    """World 0: a wetter feed at a higher rate; world 1: a slower feed belt."""
    if world == 0:
        twin.set_moisture(7.0)
        twin.set_feed_rate(260.0)
    else:
        twin.set_belt_speed(2.4, "feed_belt")


def _outputs(twin) -> dict:
    p = twin.particles()
    order = np.argsort(p["id"])
    out = {f"p.{k}": v[order] for k, v in p.items()}
    window = twin.sensor_window()["window"]
    out.update({f"w.{k}": v for k, v in window.items()})
    d = twin.diagnostics()
    for key in ("particle_count", "particle_mass", "kinetic_energy", "rebuilds", "lost_mass"):
        out[key] = np.array(d[key])
    out["outlets"] = np.array(list(d["outlet_mass"].values()))
    out["fed"] = np.array([d["inserted_mass"], *d["feeder_mass_owed"].values()])
    out["anomalies"] = np.array(repr(d["anomalies"]))
    return out


@pytest.mark.skipif(DEVICE != "cpu", reason="bit-identity is a CPU guarantee")
def test_each_world_equals_its_scene_run_alone():
    duration = 0.25
    alone = []
    for k, design in enumerate(_designs()):
        twin = dem_twin.Twin(design, device=DEVICE)
        _inputs(twin, k)
        twin.run(duration)
        alone.append(_outputs(twin))
    worlds = Worlds(_designs(), device=DEVICE)
    for k, twin in enumerate(worlds):
        _inputs(twin, k)
    worlds.run(duration)
    assert worlds.time == pytest.approx(duration, abs=worlds.dt)
    for k, twin in enumerate(worlds):
        together = _outputs(twin)
        differ = [n for n in alone[k] if not np.array_equal(alone[k][n], together[n])]
        assert not differ, f"world {k} differs from its scene alone in {differ}"
    # Both fed and struck walls, and the worlds ran apart.
    assert alone[0]["particle_count"] > 50 and alone[1]["particle_count"] > 50
    assert alone[0]["w.wall_impact_count"].sum() > 0 and alone[1]["w.wall_impact_count"].sum() > 0
    assert alone[0]["kinetic_energy"] != alone[1]["kinetic_energy"]


def test_scenes_of_other_solver_options_are_refused_by_name():
    base, other = _designs()
    other["solver"]["sort_interval"] = 7
    with pytest.raises(WorldsError, match="solver option sort_interval 7 differs"):
        Worlds([base, other], device=DEVICE)
    with pytest.raises(ValueError, match="world 1 of a batch"):
        Worlds([base, base], device=DEVICE)[1].save_checkpoint("unused.ckpt")
