"""The dem-twin command: the demo and the benchmark run for a few steps (smoke tests)."""

import json

from dem_twin import cli


def _last_json(text: str) -> dict:
    return json.loads(text[text.index("{") :])


def test_demo_runs_and_feeds_material(capsys):
    assert cli.main(["demo", "--duration", "0.1", "--report-every", "0.05"]) == 0
    summary = _last_json(capsys.readouterr().out)
    assert summary["scene"] == "demo_transfer"
    assert summary["particles"] > 0 and summary["inserted_kg"] > 0
    assert abs(summary["simulated_s"] - 0.1) < 1e-3


def test_bad_scene_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("materials: {}\n")
    assert cli.main(["run", str(bad), "--duration", "0.01"]) == 2
    assert "bad.yaml" in capsys.readouterr().err


def test_bench_prints_json(capsys):
    cli.main(["bench", "-n", "500", "--steps", "50", "--settle", "50"])
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert result["particles"] == 500 and result["particle_steps_per_s"] > 0
    assert result["contacts_per_particle"] > 1.0  # a dense bed, not a gas
