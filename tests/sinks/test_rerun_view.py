"""The rerun sink: its .rrd passes rerun's own verifier (the reference reader) and holds the
entities the default blueprint shows; the blueprint gives each plant input its own axis and
follows the newest data; its server listens on localhost only."""

import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
import rerun.blueprint as rrb

from dem_twin.liner import WearLedger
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
    meta = twin.sink_meta()
    sink.open(meta)
    ledger = WearLedger(meta["patches"])  # the demo chute's 12 mm liner
    for _ in range(4):
        twin.run(0.15)  # the stream strikes the chute from about 0.4 s
        frame = twin.frame()
        ledger.add(frame["patches"]["wear_rate_window"], 0.15)
        particles = twin.particles()
        extra = {"particles": particles, "inputs": {"belt_speed": 3.0}}
        sink.write({**frame, **extra, "liner_life": ledger.life()})
        particles["position"][:] = np.nan  # the sink copied what it logged
    assert ledger.life()["first"] >= 0
    sink.log_text("input rejected: belt_speed nan is not finite", "WARN")
    sink.close()
    assert rerun_cli("rrd", "verify", str(rrd)).returncode == 0
    printed = rerun_cli("rrd", "print", str(rrd)).stdout
    for entity in (
        "/chute/walls",
        "/chute/particles",
        "/chute/microphones",
        "/sound/mic_hood",
        "/sound_a/mic_hood",
        "/sound_bands/mic_hood",
        "/inputs/belt_speed",
        "/log",
        "/liner/days_current",
        "/liner/days_mean",
        "/chute/liner_first",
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
    assert {"/sound", "/sound_a", "/twin"} <= set(series)
    bars = [v for v in views(bp.root_container) if isinstance(v, rrb.BarChartView)]
    assert [str(v.origin) for v in bars] == ["/sound_bands"]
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


def colormap_position(rgba: np.ndarray, cmap: str = "inferno") -> np.ndarray:
    """Where on ``cmap`` [0-1] each RGBA colour lies: the centre of the nearest of its entries
    (an inverse lookup, independent of how ``colours`` computes its positions)."""
    table = matplotlib.colormaps[cmap]
    centres = (np.arange(table.N) + 0.5) / table.N
    distance = np.linalg.norm(
        rgba[:, None, :3].astype(float) - table(centres)[None, :, :3] * 255.0, axis=2
    )
    return centres[np.argmin(distance, axis=1)]


def test_colours_follow_a_log_scale():
    """Reference: a log scale gives each decade the same step along the colormap. Values at
    top x 1e-3, 1e-2, 1e-1 and 1 (top 50, not 1) are decades apart: a log map puts them at
    equal steps, where a linear map would put the lowest three within 10 % of the range (0.05,
    0.5 and 5 of 50); half a decade below the top (10^-0.5) lies midway between two of them.
    Positions are read back by inverse lookup, to within one of the colormap's 256 entries."""
    top = 50.0
    values = top * np.array([0.0, 1e-4, 1e-3, 1e-2, 1e-1, 10**-0.5, 1.0])
    rgba = colours(values)
    assert rgba.shape == (7, 4) and rgba.dtype == np.uint8
    entry = 1.0 / matplotlib.colormaps["inferno"].N
    zero, below, *decades, half, at_top = colormap_position(rgba)
    steps = np.diff([*decades, at_top])
    assert np.all(steps > 0.2), steps  # each decade a visible step (linear: 0.008, 0.08)
    np.testing.assert_allclose(steps, steps.mean(), atol=1.5 * entry)
    np.testing.assert_allclose(half, (decades[2] + at_top) / 2, atol=1.5 * entry)
    np.testing.assert_allclose(at_top, 1.0, atol=entry)  # the top: the colormap's end
    # Zero and anything three decades or more below the top share the bottom colour, kept off
    # the colormap's black end (more than 10 % up it) so bare walls show on a dark background.
    np.testing.assert_array_equal(rgba[0], rgba[1])
    np.testing.assert_array_equal(rgba[1], rgba[2])
    assert zero == below == decades[0] and zero > 0.1


def test_needs_a_file_or_a_port():
    with pytest.raises(ValueError, match="rrd"):
        RerunSink()


def test_worlds_are_shown_side_by_side(tmp_path):
    """A live batch's worlds: a 3D view each, side by side (named by scene), their walls,
    particles and microphones under /world_<k>, their sound levels on the same plots; the
    .rrd verifies."""
    from dem_twin.worlds import Worlds

    worlds = Worlds([shipped_scene("demo_transfer.yaml")] * 2)
    rrd = tmp_path / "worlds.rrd"
    sink = RerunSink(rrd=rrd)
    sink.open(worlds[0].sink_meta(), [worlds[1].sink_meta()])
    for _ in range(2):
        worlds.run(0.1)
        frames = [{**t.frame(), "particles": t.particles()} for t in worlds]
        sink.write(frames[0], frames[1:])
    sink.close()
    assert rerun_cli("rrd", "verify", str(rrd)).returncode == 0
    printed = rerun_cli("rrd", "print", str(rrd)).stdout
    for entity in (
        "/chute/walls",
        "/world_1/walls",
        "/world_1/particles",
        "/world_1/microphones",
        "/sound_a/mic_hood",
        "/sound_a/world_1/mic_hood",
    ):
        assert entity in printed, entity  # fmt: skip
    spatial = [v for v in views(blueprint(("demo_b",)).root_container)
               if isinstance(v, rrb.Spatial3DView)]  # fmt: skip
    assert [(str(v.origin), v.name) for v in spatial] == [
        ("/chute", "chute"),
        ("/world_1", "demo_b"),
    ]
