"""``dem-twin sweep``: design studies as Ray tasks on a local Ray instance with 2 CPU workers,
on the wet plate (fines fed onto a 35 deg plate; dry they roll off into the outlet, wet the
bridges hold them)."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from dem_twin import Twin
from dem_twin.sweep import SweepError, load_spec, main, run_case, sweep

PLATE = Path(__file__).parent / "ros" / "wet_plate.yaml"
DURATION = 0.8  # s: dry fines reach the outlet after about 0.5 s


def write_spec(folder: Path, variants: dict, **keys) -> Path:
    spec = {
        "name": "plate",
        "scene": str(PLATE),
        "duration": DURATION,
        "steady_after": 0.2,
        "report_every": 0.2,
        "device": "cpu",
        "variants": variants,
        **keys,
    }
    path = folder / "spec.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def rows(table: Path) -> list[dict]:
    with open(table, newline="") as f:
        return list(csv.DictReader(f))


def test_four_cases_on_two_workers(tmp_path):
    """Moisture x feed rate: each case runs the scene with its values (its feeder inserts
    its own mass flow; dry material leaves downhill, wet is held), the table holds every case,
    and a case's scene.yaml rerun alone by ``dem-twin run`` gives the same figures."""
    spec = load_spec(write_spec(tmp_path, {"moisture": [0.0, 5.0], "feed_rate": [2.0, 4.0]}))
    assert [c.name for c in spec.cases] == [
        "design-base_moisture-0_feed_rate-2",
        "design-base_moisture-0_feed_rate-4",
        "design-base_moisture-5_feed_rate-2",
        "design-base_moisture-5_feed_rate-4",
    ]
    out = tmp_path / "out"
    lines = []
    records = sweep(spec, out, workers=2, log=lines.append)
    assert [r["status"] for r in records] == ["ok"] * 4, [r.get("error") for r in records]
    assert "on Ray: 2 CPUs, 0 GPUs" in lines and sum("/4]" in s for s in lines) == 4
    by = {(r["labels"]["moisture"], r["labels"]["feed_rate"]): r for r in records}
    for (moisture, rate), r in by.items():
        twin = Twin(out / "cases" / r["case"] / "scene.yaml")
        assert twin.scene.materials[0].moisture == moisture
        # A feeder pays each event's mass in advance, one period at a time.
        kg_s = rate / 3.6
        event = twin.feeders[0].period * kg_s
        assert kg_s * DURATION <= r["run"]["inserted_kg"] <= kg_s * DURATION + event + 0.01
    for rate in (2.0, 4.0):
        dry, wet = by[0.0, rate]["figures"], by[5.0, rate]["figures"]
        assert (
            dry["downhill_t_per_h"] > 0 and dry["downhill_t_per_h"] > 3 * wet["downhill_t_per_h"]
        )
    table = rows(out / "table.csv")
    assert [t["case"] for t in table] == [r["case"] for r in records]
    assert {"moisture", "feed_rate", "peak_cell_energy_J", "downhill_t_per_h"} <= set(table[0])
    report = (out / "sweep.md").read_text()
    assert "4/4 cases finished" in report and "(peak_cell_energy_J.png)" in report
    assert (out / "peak_cell_energy_J.png").stat().st_size > 1000
    case = out / "cases" / records[1]["case"]
    assert (case / "recording.mcap").stat().st_size > 0
    again = tmp_path / "again"
    cli = [sys.executable, "-m", "dem_twin.cli", "run", str(case / "scene.yaml")]
    cli += ["--duration", str(DURATION), "--report-every", "0.2", "--steady-after", "0.2"]
    subprocess.run([*cli, "--out", str(again)], check=True, capture_output=True)
    alone = json.loads((again / "summary.json").read_text())
    assert alone["total_impact_energy_J"] == records[1]["figures"]["total_impact_energy_J"]
    assert alone["outlet_t_per_h"]["downhill"] == records[1]["figures"]["downhill_t_per_h"]


def test_a_failing_case_does_not_stop_the_others_and_a_rerun_resumes(tmp_path, capsys):
    """Moisture 20 wt % exceeds the scene's liquid.max_moisture: that case fails with the
    scene's error, the other finishes; a re-run skips the finished case and tries the failed
    one again; a finished case runs again when its record is removed or the spec changes
    what it runs."""
    path = write_spec(
        tmp_path, {"moisture": [0.0, 20.0]}, duration=0.2, steady_after=0.1, report_every=0.1
    )
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--workers", "2"]) == 1
    printed = capsys.readouterr()
    assert "1/2 cases ok" in printed.out and "design-base_moisture-20" in printed.err
    table = {t["case"]: t for t in rows(out / "table.csv")}
    assert table["design-base_moisture-0"]["status"] == "ok"
    failed = table["design-base_moisture-20"]
    assert failed["status"] == "failed" and "max_moisture" in failed["error"]
    assert "Failed cases:" in (out / "sweep.md").read_text()
    ok_record = out / "cases" / "design-base_moisture-0" / "case.json"
    stamp = ok_record.stat().st_mtime_ns

    assert main([str(path), "--out", str(out), "--workers", "2"]) == 1
    printed = capsys.readouterr().out
    assert "2 cases, 1 finished before" in printed and "[2/2] design-base_moisture-20" in printed
    assert ok_record.stat().st_mtime_ns == stamp  # not run again

    ok_record.unlink()
    assert main([str(path), "--out", str(out), "--workers", "2"]) == 1
    assert "2 cases, 0 finished before" in capsys.readouterr().out
    assert json.loads(ok_record.read_text())["status"] == "ok"

    path.write_text(path.read_text().replace("duration: 0.2", "duration: 0.3"))
    assert main([str(path), "--out", str(out), "--workers", "2"]) == 1
    assert "2 cases, 0 finished before" in capsys.readouterr().out
    assert json.loads(ok_record.read_text())["run"]["simulated_s"] == pytest.approx(0.3, abs=1e-3)


@pytest.mark.parametrize(
    "keys, message",
    [
        ({"duration": -1.0}, "duration"),
        ({"variants": {"speed": [1.0]}}, "variants"),
        ({"variants": {"belt_speed": [1.0]}}, "no belt"),
        ({"variants": {"design": {"x": "missing.yaml"}}}, "no scene file"),
        ({"variants": {"moisture": [float("nan")]}}, "finite"),
        ({"variants": {"feed_rate": [1.0]}, "feeder": "other"}, "no feeder 'other'"),
    ],
)
def test_bad_specs_are_clear_errors(tmp_path, keys, message):
    path = write_spec(tmp_path, {"moisture": [0.0]})
    spec = {**yaml.safe_load(path.read_text()), **keys}
    path.write_text(yaml.safe_dump(spec))
    with pytest.raises(SweepError, match=message):
        load_spec(path)


def test_joins_an_existing_cluster(tmp_path):
    """``--address`` runs the cases on a Ray cluster started elsewhere (here a process that
    holds a 2-CPU cluster open) instead of starting a local instance."""
    head = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, ray; ctx = ray.init(num_cpus=2, include_dashboard=False); "
            "print(ctx.address_info['gcs_address'], flush=True); sys.stdin.read()",
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        address = head.stdout.readline().strip()
        assert address, "the cluster did not start"
        spec = load_spec(write_spec(tmp_path, {"moisture": [0.0]}, duration=0.2, steady_after=0.1))
        lines = []
        records = sweep(spec, tmp_path / "out", address=address, log=lines.append)
        assert records[0]["status"] == "ok", records[0].get("error")
        assert "on Ray: 2 CPUs, 0 GPUs" in lines
    finally:
        head.communicate("", timeout=60)  # end of stdin: the holder exits, the cluster stops


def _gpu_sweep(tmp_path) -> tuple[list[dict], list[str]]:
    """The dry and the wet case on a local instance told it has one GPU (device auto)."""
    spec = load_spec(write_spec(tmp_path, {"moisture": [0.0, 5.0]}, device="auto"))
    lines = []
    records = sweep(spec, tmp_path / "out", workers=2, gpus=1, log=lines.append)
    assert "on Ray: 2 CPUs, 1 GPUs" in lines
    assert [r["device"] for r in records] == ["cuda", "cuda"]  # each case asked for the GPU
    return records, lines


def test_each_case_gets_a_gpu_where_the_cluster_has_them(tmp_path):
    """With a GPU in the cluster each case asks for it and runs on CUDA, to the end: the same
    physics as on the CPU (reference: the plate's dry and wet behaviour, as in
    test_four_cases_on_two_workers: dry fines leave downhill, at over 3 times the wet rate).
    Without CUDA it is skipped: a case that fails there must not pass it."""
    import warp as wp

    if wp.get_cuda_device_count() == 0:
        pytest.skip("no CUDA device: the GPU cases cannot run here")
    records, _ = _gpu_sweep(tmp_path)
    for r in records:
        assert r["status"] == "ok", (r["case"], r.get("error"))  # ran on device cuda, to the end
        assert r["run"]["simulated_s"] == pytest.approx(DURATION, abs=1e-3)
    dry, wet = (r["figures"]["downhill_t_per_h"] for r in records)
    assert dry > 0 and dry > 3 * wet


def test_a_gpu_case_without_cuda_is_reported_failed(tmp_path):
    """Where the cluster claims a GPU the machine lacks (CI's case), each case still asks for
    CUDA, fails with the device's error, and is reported while the sweep goes on."""
    import warp as wp

    if wp.get_cuda_device_count() > 0:
        pytest.skip("a CUDA device is here: test_each_case_gets_a_gpu_... runs instead")
    records, lines = _gpu_sweep(tmp_path)
    assert [r["status"] for r in records] == ["failed", "failed"]
    assert all("CUDA" in r["error"] for r in records), [r["error"] for r in records]
    assert sum("FAILED" in s for s in lines) == 2


def test_an_ensemble_runs_its_members_and_reports_their_spread(tmp_path):
    """Two members of the wet plate at 5 wt % with the moisture drawn at sd 1 wt %: each runs
    its own draw and feed seeds (their figures differ), and the sweep reports the members'
    mean and spread per figure and per grid cell."""
    keys = {"ensemble": {"members": 2, "perturb": {"moisture": 1.0}}, "record": False}
    spec = load_spec(write_spec(tmp_path, {"moisture": [5.0]}, **keys))
    out = tmp_path / "out"
    records = sweep(spec, out, workers=2, log=lambda s: None)
    assert [r["status"] for r in records] == ["ok", "ok"], [r.get("error") for r in records]
    for r in records:
        twin = Twin(out / "cases" / r["case"] / "scene.yaml")
        assert twin.scene.materials[0].moisture == r["labels"]["moisture_drawn"]
    energies = [r["figures"]["total_impact_energy_J"] for r in records]
    assert energies[0] != energies[1]
    table = rows(out / "ensemble.csv")
    row = next(t for t in table if t["figure"] == "total_impact_energy_J")
    assert row["combination"] == "design-base_moisture-5" and row["members"] == "2"
    assert float(row["mean"]) == pytest.approx(sum(energies) / 2)
    assert float(row["std"]) == pytest.approx(abs(energies[0] - energies[1]) / 2**0.5)
    assert "## Ensemble" in (out / "sweep.md").read_text()
    maps = np.load(out / "ensemble" / "design-base_moisture-5.npz")
    assert maps["grid_members"] == 2  # the plate's walls are planes: the impact grid's map
    assert maps["grid_impact_energy_mean"].shape == maps["grid_impact_energy_std"].shape


def test_cases_packed_as_worlds_give_the_figures_of_their_runs_alone(tmp_path):
    """``worlds: 2`` packs the two cases into one task as worlds of one solver: each case's
    figures and run record are those of the case run alone, bit for bit on the CPU, and it
    records its own MCAP."""
    spec = load_spec(write_spec(tmp_path, {"moisture": [0.0, 5.0]}, worlds=2))
    assert spec.worlds == 2
    records = sweep(spec, tmp_path / "out", workers=2, log=lambda line: None)
    assert [r["status"] for r in records] == ["ok"] * 2, [r.get("error") for r in records]
    assert [r.get("worlds") for r in records] == [2, 2]
    own = ("wall_s", "first_step_s", "real_time_factor", "worlds", "recording", "outputs")
    own += ("output_dir",)
    for case, packed in zip(spec.cases, records, strict=True):
        alone = run_case(case, str(tmp_path / "alone" / case.name), spec, "cpu")
        assert packed["figures"] == alone["figures"], case.name
        same = {k: v for k, v in packed["run"].items() if k not in own}
        assert same == {k: v for k, v in alone["run"].items() if k not in own}, case.name
    assert records[1]["figures"]["downhill_t_per_h"] != records[0]["figures"]["downhill_t_per_h"]
    case = tmp_path / "out" / "cases" / records[1]["case"]
    assert (case / "recording.mcap").stat().st_size > 0
    with pytest.raises(SweepError, match="worlds: expected a whole number"):
        load_spec(write_spec(tmp_path, {"moisture": [0.0]}, worlds=0))
