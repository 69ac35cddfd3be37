"""A study's feed seeds run as the worlds of one solver (``study.run_prepared``, ``run CASE
--seed 1 2 3``): each seed's figures equal the same seed run alone, bit for bit on the CPU,
and the command line refuses what it cannot do."""

from pathlib import Path

import numpy as np
import pytest

import dem_twin
from dem_twin.reproduce.study import Prepared, run_figures, run_prepared, seeded_scene

DEMO = Path(dem_twin.__file__).parent.parent / "config" / "scenes" / "demo_transfer.yaml"


def _prepared(seed: int, out: Path) -> Prepared:
    """The demo transfer with feed seed ``seed``: its figures, and each part's particle count
    and the particles' mean height as its sampler saw them."""
    scene = seeded_scene(DEMO, seed)
    seen = []

    def sample(twin) -> None:
        p = twin.particles()
        seen.append((len(p["id"]), float(np.mean(p["position"][:, 2])) if len(p["id"]) else 0.0))

    def finish(summary: dict, start: float) -> dict:
        return {"seen": seen, "inserted_kg": summary["inserted_kg"],
                **run_figures(summary["run"], scene)}  # fmt: skip

    return Prepared(scene, DEMO, out, 0.6, 0.3, 0.1, sample, finish)


def test_seeds_as_worlds_give_each_seed_its_figures_alone(tmp_path):
    together = run_prepared([_prepared(s, tmp_path / f"w{s}") for s in (1, 2)], "cpu")
    alone = [run_prepared([_prepared(s, tmp_path / f"a{s}")], "cpu")[0] for s in (1, 2)]
    assert together == alone
    assert together[0]["seen"] != together[1]["seen"]  # the seeds feed differently
    assert together[0]["wall_impact_energy_J"] != together[1]["wall_impact_energy_J"]
    assert sum(together[0]["wall_impact_energy_J"].values()) > 0  # the stream struck walls
    assert (tmp_path / "w2" / "summary.json").exists()  # each world's files in its own folder


def test_the_command_line_runs_several_seeds_only_where_it_can(tmp_path, capsys):
    from dem_twin.reproduce import chute_1004, roll_feeder

    with pytest.raises(SystemExit):  # no {seed} in the folder: the runs would share it
        chute_1004.main(["run", "as_built", "--seed", "1", "2", "--out", str(tmp_path / "x")])
    assert "{seed}" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # a study without worlds
        roll_feeder.main(["run", "dry", "--seed", "1", "2", "--out", str(tmp_path / "{seed}")])
    assert "one feed seed a process" in capsys.readouterr().err
