"""The rerun sink: its .rrd passes rerun's own verifier (the reference reader) and holds the
entities the default blueprint shows; the blueprint gives each plant input its own axis and
follows the newest data; its server listens on localhost only."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rerun.blueprint as rrb

from dem_twin.live import LiveTwin
from dem_twin.resources import shipped_scene
from dem_twin.sinks.rerun_view import INPUTS, RerunSink, blueprint, colours
from dem_twin.twin import Twin

RERUN = Path(sys.executable).parent / "rerun"


def rerun_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(RERUN), *args], capture_output=True, text=True, timeout=120)


def listening(port: int) -> list[str]:
    """Local addresses (hex, as /proc/net/tcp writes them) listening on ``port``."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            address, state = fields[1], fields[3]
            if state == "0A" and int(address.split(":")[1], 16) == port:
                found.append(address.split(":")[0])
    return found


def test_rrd_verifies_and_holds_the_views_entities(tmp_path):
    twin = Twin(shipped_scene("demo_transfer.yaml"))
    rrd = tmp_path / "run.rrd"
    sink = RerunSink(rrd=rrd)
    sink.open(twin.sink_meta())
    for _ in range(3):
        twin.run(0.1)
        frame = twin.frame()
        particles = twin.particles()
        sink.write({**frame, "particles": particles, "inputs": {"belt_speed": 3.0}})
        particles["position"][:] = np.nan  # the sink copied what it logged
    sink.log_text("input rejected: belt_speed nan is not finite", "WARN")
    sink.close()
    assert rerun_cli("rrd", "verify", str(rrd)).returncode == 0
    printed = rerun_cli("rrd", "print", str(rrd)).stdout
    for entity in (
        "/chute/walls",
        "/chute/particles",
        "/chute/microphones",
        "/sound/mic_hood",
        "/inputs/belt_speed",
        "/log",
    ):
        assert entity in printed, entity
    # Every log line is on sim_time (the scene line too), so the log view, on sim_time, shows it.
    chunks = rerun_cli("rrd", "print", "-vv", str(rrd)).stdout.split("Chunk(")
    logs = [c for c in chunks if " - /log - " in c]
    assert logs and all("index_name: sim_time" in c for c in logs)


def views(container) -> list:
    """The views in a blueprint container, depth first."""
    found = []
    for part in container.contents:
        found += views(part) if isinstance(part, rrb.Container) else [part]
    return found


def test_blueprint_gives_each_plant_input_its_own_axis_and_follows_the_data():
    live = LiveTwin(Twin(shipped_scene("demo_transfer.yaml")), realtime=False)
    bp = blueprint()
    plots = [v for v in views(bp.root_container) if isinstance(v, rrb.TimeSeriesView)]
    series = {str(v.origin): v.name for v in plots}
    assert set(INPUTS) == set(live.inputs)  # every input the live loop logs, no other
    for name, channel in live.inputs.items():
        # one view per input (not /inputs as a whole), named with the live loop's unit
        assert series[f"/inputs/{name}"] == f"{name.replace('_', ' ')} [{channel.unit}]"
    assert "/inputs" not in series
    assert {"/sound", "/twin"} <= set(series)
    assert str(bp.time_panel.play_state) == "following"  # a loaded file opens at its end
    assert str(bp.time_panel.timeline) == "sim_time"


def test_server_binds_to_localhost_unless_told_otherwise(tmp_path):
    port = 29000 + (abs(hash(str(tmp_path))) % 1000)
    sink = RerunSink(port=port)
    sink.open({"scene": "empty", "triangles": np.zeros((0, 3, 3)), "microphones": []})
    try:
        assert listening(port) == ["0100007F"]  # 127.0.0.1, nothing else
    finally:
        sink.close()


def test_colours_follow_a_log_scale():
    rgba = colours(np.array([0.0, 1e-6, 1e-3, 1.0]))
    assert rgba.shape == (4, 4) and rgba.dtype == np.uint8
    # Zero and anything three decades below the top share the bottom colour; the top differs.
    np.testing.assert_array_equal(rgba[0], rgba[1])
    np.testing.assert_array_equal(rgba[1], rgba[2])
    assert not np.array_equal(rgba[2], rgba[3])


def test_needs_a_file_or_a_port():
    with pytest.raises(ValueError, match="rrd"):
        RerunSink()
