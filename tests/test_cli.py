"""The dem-twin command: the demo (the node driven by the demo bag) and the benchmark,
run briefly (smoke tests)."""

import json
import subprocess
import sys

import pytest
import yaml

from dem_twin import cli

from .ros.test_msgs_roundtrip import next_domain_id, ros_env


def _last_json(text: str) -> dict:
    return json.loads(text[text.index("{") :])


def _cuda_available() -> bool:
    import warp as wp

    from dem_twin.core import init_device

    init_device("cpu")
    return wp.is_cuda_available()


def test_demo_runs_the_node_from_the_bag(tmp_path):
    """The main job, shortened to 1 s: the node in its own process, fed from the demo bag."""
    env = ros_env(tmp_path, next_domain_id())
    run = subprocess.run(
        [sys.executable, "-m", "dem_twin.cli", "demo", "--duration", "1.0", "--out", tmp_path],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    summary = json.loads(run.stdout.strip().splitlines()[-1])
    assert summary["scene"] == "demo_transfer" and summary["node_exit_code"] == 0
    assert summary["simulated_s"] == pytest.approx(1.0, abs=1e-3)  # two 0.5 s windows
    assert summary["windows"] == 2 and summary["impact_energy_J"] > 0
    assert set(summary["sound_level_dB"]) == {"mic_hood", "mic_walkway"}
    assert set(summary["sound_level_dBA"]) == {"mic_hood", "mic_walkway"}
    # The bag's first second: belt at 3.0 m/s (the ramp starts at 1.0 s), 4 wt %, 200 t/h.
    assert summary["inputs_played"] >= 30
    assert summary["inputs_in_force"]["belt_speed_m_s"] == pytest.approx(3.0, abs=0.05)
    assert summary["inputs_in_force"]["moisture_wt_pct"] == 4.0
    assert "impact energy on the walls" in run.stdout and "sound levels" in run.stdout
    # Its closing lines say whether the run had anomalies (the demo chute holds its lime).
    assert summary["anomaly_count"] == 0 and summary["anomaly_warnings"] == []
    assert "anomalies: none" in run.stdout
    # Its files in one place, named by the summary: the node's record (written on SIGINT),
    # its log and the summary.
    assert summary["files"]["directory"] == str(tmp_path)
    for name in ("summary.json", "grids.npz", "energy_map.png", "node.log", "demo_summary.json"):
        assert (tmp_path / name).is_file(), name
    record = json.loads((tmp_path / "summary.json").read_text())
    # The node runs on (as fast as it can) until the demo has every input of the span and
    # stops it: its record holds the demo's two windows, and any it finished meanwhile.
    assert record["scene"] == "demo_transfer" and record["frames"] >= 2
    assert record["simulated_s"] >= summary["simulated_s"] - 1e-3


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


def test_bench_live_paces_the_live_loop(capsys):
    """``dem-twin bench live`` runs the node's loop against the wall clock, with scene keys
    overridden (here the time step doubled) and, with ``--profile``, each kernel's device time
    (timed on CUDA only; on the CPU the profiled steps must still run)."""
    scene = "tests/ros/wet_plate.yaml"
    args = ["bench", "live", scene, "--wall", "0.5", "--fill", "0.02", "--window", "0.05"]
    cli.main(args)
    plain = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    cli.main(args + ["--set", "solver.time_step_factor=0.1", "--profile"])
    coarse = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert coarse["dt_s"] == pytest.approx(2 * plain["dt_s"])
    assert coarse["overrides"] == {"solver": {"time_step_factor": 0.1}}
    assert "kernel_ms_per_step" in coarse and "kernel_ms_per_step" not in plain
    for r in (plain, coarse):
        assert r["live_wall_s"] >= 0.5 and r["live_real_time_factor"] > 0
        # Simulated time the loop advanced is what it could do, or what the clock allowed.
        assert r["live_real_time_factor"] <= 1.05


def test_help_lists_every_command_and_each_says_what_it_does(capsys):
    """``dem-twin --help`` lists every command; each command's own help gives its whole first
    paragraph, ending where its sentence ends (a first line alone stopped mid-sentence)."""
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    listing = capsys.readouterr().out
    for name in ("demo", "run", *cli.COMMANDS):
        assert f"    {name} " in listing or f"    {name}\n" in listing, name
    for name in ("replay", "play", "compare", "sweep", "sound-calibrate", "calibrate"):
        with pytest.raises(SystemExit):
            cli.main([name, "-h"])
        text = capsys.readouterr().out
        description = " ".join(text.split("\n\n")[1].split())
        assert description.endswith((".", ":")), (name, description)
    with pytest.raises(SystemExit):
        cli.main(["run", "-h"])
    assert "simulated seconds (default 4)" in " ".join(capsys.readouterr().out.split())


def test_node_help_prints_help_and_does_not_start_the_node(capsys):
    assert cli.main(["node", "--help"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("usage: dem-twin node") and "belt_speed_range" in text


def _scene_file(tmp_path, **changes) -> str:
    data = {
        "materials": {"rock": {"density": 2600, "youngs_modulus": 5e7, "poisson_ratio": 0.25,
                               "restitution": 0.5, "friction": 0.5}},
        "planes": [{"name": "floor", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "rock"}],
        "particles": [{"position": [0, 0, 0.01], "radius": 0.01, "material": "rock"}],
        "domain": {"lower": [-0.5, -0.5, -0.5], "upper": [0.5, 0.5, 0.5]},
        **changes,
    }  # fmt: skip
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _run(*args) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "dem_twin.cli", "run", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_run_is_quiet_times_the_simulation_alone_and_closes_with_its_anomalies(tmp_path):
    """A run by a shipped scene's name prints no Warp module lines or CUDA driver warning,
    its real-time factor leaves out the first (compiling) step, and its closing line says
    there was no anomaly; a particle shot out of the domain is a warning naming the face."""
    run = _run("demo_transfer", "--duration", "0.02", "--report-every", "0.01")
    assert run.returncode == 0, run.stderr
    assert "Module " not in run.stdout and "Warp CUDA warning" not in run.stdout + run.stderr
    summary = _last_json(run.stdout[: run.stdout.rindex("}") + 1])
    simulated = summary["simulated_s"] - summary["dt_s"]
    assert summary["real_time_factor"] == pytest.approx(simulated / summary["wall_s"])
    assert summary["first_step_s"] > 0
    assert run.stdout.rstrip().splitlines()[-1].startswith("anomalies: none")
    fast = [
        {"position": [0, 0, 0.1], "velocity": [20.0, 0, 0], "radius": 0.01, "material": "rock"}
    ]
    run = _run(_scene_file(tmp_path, particles=fast), "--duration", "0.05")
    assert run.returncode == 0, run.stderr
    assert "WARNING: 1 particle(s), 0.0109 kg, left the domain (through x+ 0.0109 kg; last " \
        "touched (no wall touched) 0.0109 kg)" in run.stdout  # fmt: skip


@pytest.mark.skipif(_cuda_available(), reason="the machine has a GPU")
def test_cuda_without_a_gpu_is_a_clear_error(tmp_path):
    run = _run(_scene_file(tmp_path), "--duration", "0.01", "--device", "cuda")
    assert run.returncode == 2
    assert "device 'cuda' is not available here (no CUDA device; devices: ['cpu'])" in run.stderr
    assert "Traceback" not in run.stderr


def test_run_writes_a_checkpoint_that_a_second_run_continues(tmp_path):
    """``--checkpoint`` leaves the run's last part in a file; ``--resume`` continues it: the
    second run starts at the first one's end and ends a duration later, with the particles
    the first one fed still there; a checkpoint of another scene is a clear error."""
    ck = tmp_path / "demo.ckpt"
    first = _run("demo_transfer", "--duration", "0.04", "--report-every", "0.02",
                 "--checkpoint", str(ck))  # fmt: skip
    assert first.returncode == 0, first.stderr
    before = _last_json(first.stdout[: first.stdout.rindex("}") + 1])
    second = _run("demo_transfer", "--duration", "0.02", "--resume", str(ck))
    assert second.returncode == 0, second.stderr
    after = _last_json(second.stdout[: second.stdout.rindex("}") + 1])
    said = second.stdout.split(f"continuing from checkpoint {ck} at t=")[1].split(" s")[0]
    assert float(said) == pytest.approx(before["simulated_s"], rel=1e-3)
    assert after["simulated_s"] == pytest.approx(before["simulated_s"] + 0.02, abs=after["dt_s"])
    assert after["inserted_kg"] >= before["inserted_kg"] > 0
    other = _run(_scene_file(tmp_path), "--duration", "0.01", "--resume", str(ck))
    assert other.returncode == 2
    assert f"{ck}: taken from another scene or model" in other.stderr


def test_bench_worlds_runs_copies_as_worlds(capsys):
    """``dem-twin bench worlds`` runs the scene alone, then as copies in one solver: every
    world does the work of the scene alone (the same feed, bit for bit on the CPU, so the same
    particles), and ``--profile`` adds each kernel's device time (empty on the CPU)."""
    scene = "tests/ros/wet_plate.yaml"
    args = ["bench", "worlds", scene, "--copies", "1", "2", "--fill", "0.02", "--span", "0.02"]
    cli.main(args + ["--profile"])
    alone, two = (json.loads(line) for line in capsys.readouterr().out.strip().splitlines()[-2:])
    assert (alone["worlds"], two["worlds"]) == (1, 2)
    assert two["particles_active"] == 2 * alone["particles_active"] > 0
    assert two["throughput_gain_over_alone"] > 0 and "kernel_ms_per_step" in two
