"""A sweep's ensembles (dem_twin/ensemble.py): members drawn around each combination of the
variants with the asked spreads (checked against the normal distribution's sampling bounds),
reproducibly, each with its own feed seeds; and the members' statistics against members of
known figures and patch maps."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from dem_twin.ensemble import Ensemble, statistics
from dem_twin.scene import load_scene
from dem_twin.sweep import SweepError, load_spec

from .test_sweep import write_spec


def test_members_are_drawn_around_each_combination_reproducibly(tmp_path):
    keys = {"ensemble": {"members": 3, "seed": 7, "perturb": {"moisture": 3.0}}}
    keys["ensemble"]["perturb"]["material"] = {"friction": 0.1}
    spec = load_spec(write_spec(tmp_path, {"moisture": [2.0, 5.0]}, **keys))
    names = [c.name for c in spec.cases]
    assert names == [f"design-base_moisture-{m}_member-{k:02d}" for m in (2, 5) for k in range(3)]
    seeds = set()
    for case in spec.cases:
        fines = case.scene["materials"]["fines"]
        assert fines["moisture"] == case.labels["moisture_drawn"] >= 0.0
        assert fines["friction"] == case.labels["material.friction_drawn"] > 0.0
        seeds |= {f["seed"] for f in case.scene["feeders"]}
        scene = load_scene(copy.deepcopy(case.scene))  # each member a valid scene
        assert scene.liquid.max_moisture >= case.labels["moisture_drawn"]
    assert len(seeds) == 6  # every member its own feed seed
    # Around the combination's moisture: six draws of sd 3 lie within 4 sd of it.
    for case in spec.cases:
        assert abs(case.labels["moisture_drawn"] - case.labels["moisture"]) < 12.0
    assert min(c.labels["moisture_drawn"] for c in spec.cases) == 0.0  # clipped at dry
    # A member drawn wetter than the scene's liquid.max_moisture (10) has it raised to fit.
    keys["ensemble"]["perturb"]["moisture"] = 20.0
    wet = load_spec(write_spec(tmp_path, {"moisture": [5.0]}, **keys)).cases
    wettest = max(wet, key=lambda c: c.labels["moisture_drawn"])
    assert wettest.labels["moisture_drawn"] > 10.0
    assert load_scene(wettest.scene).liquid.max_moisture == wettest.labels["moisture_drawn"]
    keys["ensemble"]["perturb"]["moisture"] = 3.0
    again = load_spec(write_spec(tmp_path, {"moisture": [2.0, 5.0]}, **keys))
    assert [c.scene for c in again.cases] == [c.scene for c in spec.cases]


def test_draws_have_the_asked_spread():
    """4,000 members: the mean within 4 standard errors of the base, the sample variance
    within the chi-square's 0.01 % bounds, and the share clipped at zero moisture (base 0.5,
    sd 1: P(z < -0.5) = 0.3085) within 4 binomial standard errors."""
    n = 4000
    ensemble = Ensemble(n, 3, {"moisture": 1.0, "belt_speed": 0.2}, {"restitution": 0.5})
    base = {"moisture": 0.5, "belt_speed": 2.6, "material.restitution": 0.8}
    draws = [ensemble.draw(0, k, base) for k in range(n)]
    speed = np.array([d["belt_speed"] for d in draws])
    assert abs(speed.mean() - 2.6) < 4 * 0.2 / math.sqrt(n)
    # (n - 1) s^2 / sigma^2 ~ chi2(n - 1): mean n - 1, sd sqrt(2 (n - 1)); 0.01 %: 3.9 sd.
    chi2 = (n - 1) * speed.var(ddof=1) / 0.2**2
    assert abs(chi2 - (n - 1)) < 3.9 * math.sqrt(2 * (n - 1))
    moisture = np.array([d["moisture"] for d in draws])
    assert moisture.min() == 0.0
    share = np.mean(moisture == 0.0)
    assert abs(share - 0.3085) < 4 * math.sqrt(0.3085 * 0.6915 / n)
    restitution = np.array([d["material.restitution"] for d in draws])
    assert restitution.max() == 1.0 and restitution.min() > 0.0
    assert len({d["feed_seed"] for d in draws}) == n
    # Another combination draws other members.
    assert ensemble.draw(1, 0, base) != ensemble.draw(0, 0, base)


def test_statistics_of_members_of_known_figures_and_maps(tmp_path):
    """Three members with total impact energies 1, 2 and 3 J: mean 2, s 1, standard error
    1 / sqrt(3); their patch maps 0, 2 and 4 J/m^2 on a patch: mean 2, s 2. A failed member
    and a case of another combination are not counted."""
    cases = tmp_path / "cases"
    records = []
    for k, value in enumerate((1.0, 2.0, 3.0)):
        name = f"design-base_member-{k:02d}"
        (cases / name).mkdir(parents=True)
        np.savez(
            cases / name / "patches.npz",
            centre=np.zeros((2, 3)),
            wall=np.array(["plate", "plate"]),
            impact_energy_per_m2=np.array([2.0 * k, 5.0]),
            wear_rate=np.array([0.0, 1e-9 * k]),
        )
        grid = np.full((2, 1, 1), value)
        np.savez(cases / name / "grids.npz", lower=np.zeros(3), cell_size=0.1, impact_energy=grid)
        records.append(
            {
                "case": name,
                "labels": {"design": "base", "member": k},
                "status": "ok",
                "figures": {"total_impact_energy_J": value},
            }
        )
    records.append({"case": "design-base_member-03", "labels": {"member": 3}, "status": "failed"})
    records.append(
        {
            "case": "design-other_member-00",
            "labels": {"design": "other", "member": 0},
            "status": "ok",
            "figures": {"total_impact_energy_J": 50.0},
        }
    )
    rows = statistics(records, cases, tmp_path)
    row = next(r for r in rows if r["combination"] == "design-base")
    assert row["members"] == 3 and row["mean"] == pytest.approx(2.0)
    assert row["std"] == pytest.approx(1.0)
    assert row["standard_error"] == pytest.approx(1.0 / math.sqrt(3.0))
    other = next(r for r in rows if r["combination"] == "design-other")
    assert other["members"] == 1 and math.isnan(other["std"])
    maps = np.load(tmp_path / "ensemble" / "design-base.npz")
    assert maps["members"] == 3
    assert maps["impact_energy_per_m2_mean"] == pytest.approx([2.0, 5.0])
    assert maps["impact_energy_per_m2_std"] == pytest.approx([2.0, 0.0])
    assert maps["wear_rate_std"] == pytest.approx([0.0, 1e-9])
    assert maps["grid_impact_energy_mean"] == pytest.approx(np.full((2, 1, 1), 2.0))
    assert maps["grid_impact_energy_std"] == pytest.approx(np.full((2, 1, 1), 1.0))
    assert (tmp_path / "ensemble.csv").read_text().startswith("combination,figure,members")


def test_a_perturbation_the_scene_refuses_is_an_error_at_load(tmp_path):
    """Lime's calibration holds for its Young's modulus: an ensemble that draws the stiffness
    of the 633 chute's lime is refused when the spec is read, naming the scene's reason."""
    spec = {
        "name": "stiffness",
        "scene": str(Path("config/scenes/chute_633.yaml").resolve()),
        "duration": 1.0,
        "ensemble": {"members": 2, "perturb": {"material": {"youngs_modulus": 0.2}}},
    }
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(spec))
    with pytest.raises(SweepError, match=r"spec.yaml: ensemble.perturb: .*youngs_modulus"):
        load_spec(path)


@pytest.mark.parametrize(
    "ensemble, message",
    [
        ({"members": 1}, "ensemble.members: expected an integer >= 2"),
        ({"members": 3, "perturb": {"speed": 1.0}}, "ensemble.perturb: expected a mapping"),
        ({"members": 3, "perturb": {"moisture": -1.0}}, r"ensemble.perturb.moisture: .*>= 0"),
        ({"members": 3, "perturb": {"material": {"colour": 0.1}}}, "ensemble.perturb.material"),
        ({"members": 3, "perturb": {"belt_speed": 0.1}}, "ensemble.perturb.belt_speed: the scene"),
        ({"members": 3, "extra": 1}, "ensemble: unknown keys"),
    ],
)
def test_bad_ensembles_are_clear_errors(tmp_path, ensemble, message):
    path = write_spec(tmp_path, {"moisture": [0.0]}, ensemble=ensemble)
    with pytest.raises(SweepError, match=rf"spec.yaml: {message}"):
        load_spec(path)
    assert yaml.safe_load(path.read_text())["ensemble"] == ensemble


def test_a_live_ensemble_runs_its_members_as_worlds_with_their_input_offsets(tmp_path):
    """An ensemble file's members around the demo chute run as worlds beside it: each
    member's bulk material drawn (friction, here), its feeders on their own seeds, and each
    plant input reaching it with the member's offset (the moisture known to 1 wt %, the belt
    speed to 0.1 m/s); the worlds then run apart."""
    from dem_twin.ensemble import live_worlds
    from dem_twin.live import LiveTwin
    from dem_twin.resources import shipped_scene

    spec = tmp_path / "ensemble.yaml"
    spec.write_text(
        "members: 3\nseed: 4\nperturb: {moisture: 1.0, belt_speed: 0.1, "
        "material: {friction: 0.1}}\n"
    )
    twin, offsets = live_worlds(shipped_scene("demo_transfer.yaml"), ensemble_file=spec)
    live = LiveTwin(twin, realtime=False, window=0.05)
    live.offsets = offsets
    worlds = live.worlds()
    assert len(worlds) == 4 and len(offsets) == 3
    assert len({round(o["moisture"], 9) for o in offsets}) == 3  # drawn apart
    frictions = [t.scene.materials[0].friction for t in worlds]
    assert frictions[0] == 0.3 and len(set(frictions)) == 4  # lime's, then each member's
    seeds = [t.scene.feeders[0].seed for t in worlds]
    assert len(set(seeds)) == 4
    assert live.offer("moisture", 5.0) == "" and live.offer("belt_speed", 3.2) == ""
    for t, o in zip(worlds, [{"moisture": 0.0, "belt_speed": 0.0}, *offsets], strict=True):
        assert t.moisture(0) == pytest.approx(min(max(5.0 + o["moisture"], 0.0), 10.0))
        assert t.belt_speed("feed_belt") == pytest.approx(3.2 + o["belt_speed"])
    twin.step(400)
    ke = [t.diagnostics()["kinetic_energy"] for t in worlds]
    assert len(set(ke)) == 4
