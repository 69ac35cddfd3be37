"""A study run cut off goes on from its checkpoint (``run CASE --resume``): the run resumed
gives the figures and files of the same run never stopped, bit for bit on the CPU, and a
resume that cannot go on says why."""

import json
from pathlib import Path

import numpy as np
import pytest

import dem_twin
from dem_twin.offline import ResumeError
from dem_twin.reproduce.chute_886 import BuildUp
from dem_twin.reproduce.study import Prepared, run_figures, run_prepared, seeded_scene

DEMO = Path(dem_twin.__file__).parent.parent / "config" / "scenes" / "demo_transfer.yaml"
DURATION, STEADY, PART = 0.6, 0.25, 0.05


class Killed(Exception):
    """The run's process killed (a device call's limit, the end of a session)."""


def _prepared(out: Path, seed: int = 1, resume: bool = False, kill_at=None, duration=DURATION):
    """The demo transfer with feed seed ``seed`` into ``out``, sampled by the 886 study's
    ``BuildUp`` (its series in ``out``); ``kill_at`` [s]: the run dies at the first part at or
    after it, once the sampler has written that part's row but before its checkpoint (one
    after every part)."""
    scene = seeded_scene(DEMO, seed)
    out.mkdir(parents=True, exist_ok=True)
    build = BuildUp(out / "series.jsonl", resume)

    def sample(twin) -> None:
        build(twin)
        if kill_at is not None and twin.time >= kill_at - PART / 2:
            raise Killed

    def finish(summary: dict, start: float) -> dict:
        return {"series": build.rows, "inserted_kg": summary["inserted_kg"],
                "span_s": summary["run"]["summary_span_s"],
                **run_figures(summary["run"], scene)}  # fmt: skip

    ck = out / "checkpoint.npz"
    return Prepared(scene, DEMO, out, duration, STEADY, PART, sample, finish, ck, resume, 0.0)


def _files(out: Path) -> dict:
    """The run folder's files as a run leaves them (the summary without its clock)."""
    summary = json.loads((out / "summary.json").read_text())
    with np.load(out / "grids.npz") as g:
        grids = {k: g[k] for k in g.files}
    text = {n: (out / n).read_text() for n in ("flows.csv", "microphones.csv", "ke_profile.csv")}
    return {"summary": summary, "grids": grids, **text}


@pytest.mark.parametrize("kill_at", [0.15, 0.4])  # before the steady span, and inside it
def test_a_run_cut_off_goes_on_as_if_it_had_never_stopped(tmp_path, kill_at):
    whole = run_prepared([_prepared(tmp_path / "whole")], "cpu")[0]
    assert not (tmp_path / "whole" / "checkpoint.npz").exists()  # done: nothing to resume
    cut = tmp_path / "cut"
    with pytest.raises(Killed):
        run_prepared([_prepared(cut, kill_at=kill_at)], "cpu")
    assert (cut / "checkpoint.npz").exists()
    rows = [json.loads(line) for line in (cut / "series.jsonl").read_text().splitlines()]
    assert rows[-1]["time_s"] == pytest.approx(kill_at, abs=1e-4)  # a row past the checkpoint
    resumed = run_prepared([_prepared(cut, resume=True)], "cpu")[0]
    assert json.dumps(resumed) == json.dumps(whole)  # (as text: NaN centroids compare equal)
    assert len(resumed["series"]) == round(DURATION / PART)  # each part once
    a, b = _files(tmp_path / "whole"), _files(cut)
    assert a["summary"] == b["summary"]
    assert a["grids"].keys() == b["grids"].keys()
    for k in a["grids"]:
        np.testing.assert_array_equal(a["grids"][k], b["grids"][k], err_msg=k)
    for name in ("flows.csv", "microphones.csv", "ke_profile.csv"):
        assert a[name] == b[name], name
    assert sum(whole["wall_impact_energy_J"].values()) > 0  # the span saw the stream strike
    assert whole["span_s"][0] == pytest.approx(STEADY, abs=1e-4)


def test_a_resume_that_cannot_go_on_says_why(tmp_path):
    with pytest.raises(ResumeError, match="no checkpoint"):
        run_prepared([_prepared(tmp_path / "never", resume=True)], "cpu")
    cut = tmp_path / "cut"
    with pytest.raises(Killed):
        run_prepared([_prepared(cut, kill_at=0.1)], "cpu")
    with pytest.raises(ResumeError, match="0.8 s|steps in"):  # another run's length
        run_prepared([_prepared(cut, resume=True, duration=0.8)], "cpu")
    with pytest.raises(ResumeError, match="alone"):  # worlds keep no checkpoint
        run_prepared([_prepared(cut, resume=True), _prepared(tmp_path / "b", 2)], "cpu")


def test_the_886_study_resumes_only_the_run_it_began(tmp_path, capsys):
    from dem_twin.reproduce import chute_886

    out = tmp_path / "run"
    out.mkdir()
    (out / "run.json").write_text(json.dumps({"design": "wet_4", "seed": 1, "device": "cpu"}))
    assert chute_886.main(["run", "wet_6", "--seed", "1", "--out", str(out), "--resume"]) == 2
    assert "design 'wet_4', not 'wet_6': another run" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        chute_886.main(["run", "wet_6", "--seed", "1", "2", "--out", f"{tmp_path}/{{seed}}",
                        "--resume"])  # fmt: skip
    assert "worlds keep no checkpoint" in capsys.readouterr().err
