"""The node's MCAP recording, read back by mcap (CRCs validated) and rosbags; replays of it
(identical to each other and to the recorded run, window for window); another
scene under the same inputs; offline runs' recordings, made without rclpy and decoded by it
to the node's messages; dem-twin play driving a node; and a recording cut short by SIGKILL."""

import importlib
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.serialization import deserialize_message
from rosbags.highlevel import AnyReader
from std_msgs.msg import Float32

from dem_msgs.msg import TwinStatus
from dem_twin.ros import messages
from dem_twin.ros.bag import type_name
from dem_twin.sinks import window_messages
from dem_twin.sinks.cdr import CdrEncoder

from ..sinks.test_rerun_view import rerun_cli
from .test_msgs_roundtrip import next_domain_id, ros_env
from .test_node import Probe, start_node

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

OUTPUTS = {
    "/dem_twin/impact_energy": "dem_msgs/msg/ImpactEnergyGrid",
    "/dem_twin/impact_energy/cloud": "sensor_msgs/msg/PointCloud2",
    "/dem_twin/sound_levels": "dem_msgs/msg/SoundLevels",
    "/dem_twin/status": "dem_msgs/msg/TwinStatus",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/clock": "rosgraph_msgs/msg/Clock",
    "/belt_speed": "std_msgs/msg/Float32",
}


def grids(path) -> dict:
    """Decoded impact-energy windows of a recording: stamp [ns] -> energy per cell."""
    out = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        for _, _, message, grid in reader.iter_decoded_messages(
            topics=["/dem_twin/impact_energy"]
        ):
            out[message.publish_time] = np.array(grid.energy, np.float32)
    return out


def _belt(probe):
    return probe.got["status"][-1].belt_speed if probe.got["status"] else None


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """A run as fast as possible, recorded, with one good and one bad belt speed sent."""
    tmp = tmp_path_factory.mktemp("record")
    bag = tmp / "run.mcap"
    domain = next_domain_id()
    process = start_node(
        domain, tmp, "realtime:=false", "window:=0.05", "record:=true", f"record_path:={bag}"
    )
    probe = Probe(domain)
    try:
        probe.send_until("belt_speed", 3.4, lambda: _belt(probe) == pytest.approx(3.4))
        before = probe.rejected("belt_speed")
        probe.inputs["belt_speed"].publish(Float32(data=math.nan))
        probe.spin_until(lambda: probe.rejected("belt_speed") > before)
        probe.spin_until(lambda: len(probe.got["grid"]) >= 8)
    finally:
        probe.close()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=60)
    assert process.returncode == 0
    return bag, probe


def test_recording_opens_in_both_readers_with_scene_inputs_and_outputs(recording):
    bag, probe = recording
    with open(bag, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        types = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        attachments = {a.name for a in reader.iter_attachments()}
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        assert sum(1 for _ in reader.iter_messages()) == summary.statistics.message_count
    for topic, kind in OUTPUTS.items():
        assert types[topic] == kind, topic
    assert {
        "scene.yaml",
        "meshes/demo_chute.stl",
        "parameters.yaml",
        "scene_source/demo_transfer.yaml",
    } <= attachments
    # Inputs: log time when received, publish time the sender's source timestamp (a moment
    # before); the same values again on the applied channel, stamped when they took effect.
    with open(bag, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        sent = [m for _, _, m in reader.iter_messages(topics=["/belt_speed"])]
        applied = [m for _, _, m in reader.iter_messages(topics=["/dem_twin/applied/belt_speed"])]
    assert len(sent) == len(applied) > 1
    assert all(0 <= m.log_time - m.publish_time < 1e9 for m in sent)
    assert [m.data for m in sent] == [m.data for m in applied]
    assert metadata["dem_twin"]["scene"] == "demo_transfer"
    assert "rosbag2" in metadata
    # rerun's MCAP reader (a third, independent one) checks the file's structure too.
    check = rerun_cli("mcap", "check", str(bag))
    assert check.returncode == 0, check.stdout + check.stderr
    with AnyReader([bag]) as reader:
        speeds = [
            reader.deserialize(raw, c.msgtype).data
            for c, _, raw in reader.messages()
            if c.topic == "/belt_speed"
        ]
        counts = {c.topic: c.msgcount for c in reader.connections}
    # Inputs as received: the repeats of the good value and the rejected NaN.
    assert speeds[:-1] == pytest.approx([3.4] * (len(speeds) - 1)) and math.isnan(speeds[-1])
    # Every window the probe saw is in the recording, equal.
    recorded = grids(bag)
    assert counts["/dem_twin/impact_energy"] >= len(probe.got["grid"])
    for g in probe.got["grid"]:
        key = g.header.stamp.sec * 1_000_000_000 + g.header.stamp.nanosec
        np.testing.assert_array_equal(recorded[key], np.frombuffer(g.energy, np.float32))


def _replay(bag, out, *extra, cwd=None) -> subprocess.CompletedProcess:
    where = ["--out", str(out)] if out is not None else []
    return subprocess.run(
        [sys.executable, "-m", "dem_twin.cli", "replay", str(bag), *where, *extra],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=cwd,
    )


def test_replays_are_identical_and_reproduce_the_recorded_run(recording, tmp_path):
    bag, _ = recording
    for name in ("a", "b"):
        run = _replay(bag, tmp_path / name)
        assert run.returncode == 0, run.stderr
    a, b = grids(tmp_path / "a" / "replay.mcap"), grids(tmp_path / "b" / "replay.mcap")
    original = grids(bag)
    assert list(a) == list(b) and len(a) >= 8
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    # The replay's windows are the recorded run's, cell for cell: on the CPU the inputs land
    # on the steps they took effect at, and simulated time does not depend on batching.
    assert list(a) == list(original)
    for key in a:
        np.testing.assert_array_equal(a[key], original[key])
    # A replay's folder holds the run's files too, so replays compare as runs do.
    report = subprocess.run(
        [sys.executable, "-m", "dem_twin.cli", "compare", str(tmp_path / "a"),
         str(tmp_path / "b"), "--out", str(tmp_path / "comparison")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert report.returncode == 0, report.stderr
    text = (tmp_path / "comparison" / "comparison.md").read_text()
    assert "| a |" in text and "| b |" in text


def test_replay_through_another_scene(recording, tmp_path):
    """The same inputs through another design, into the working directory's BAG_replay/ (no
    --out): the belt speeds are rejected there (a plate has no belt), each reason counted."""
    bag, _ = recording
    run = _replay(bag, None, "--scene", str(HERE / "wet_plate.yaml"), cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "scene: wet_plate" in run.stdout
    result = yaml.safe_load(run.stdout)
    assert result["files"] == str(tmp_path / "run_replay")
    assert result["rejected"] == sum(result["rejections"].values()) > 0
    # Each reason once with its count: the belt speeds (a plate has no belt), and the NaN the
    # recorded run rejected too.
    assert set(result["rejections"]) == {
        "belt_speed 3.4 m/s: scene wet_plate has no belt: a belt speed drives nothing",
        "belt_speed nan is not finite",
    }
    with open(tmp_path / "run_replay" / "replay.mcap", "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        scene = next(a.data for a in reader.iter_attachments() if a.name == "scene.yaml")
    assert b"wet_plate" in scene
    assert len(grids(tmp_path / "run_replay" / "replay.mcap")) >= 8
    assert (tmp_path / "run_replay" / "summary.json").is_file()


def test_sigkill_leaves_a_recording_missing_at_most_the_last_second(tmp_path):
    bag = tmp_path / "killed.mcap"
    domain = next_domain_id()
    process = start_node(
        domain, tmp_path, "realtime:=true", "window:=0.05", "record:=true", f"record_path:={bag}"
    )
    probe = Probe(domain)
    try:
        probe.spin_until(lambda: len(probe.got["status"]) >= 4)
    finally:
        probe.close()
    killed_at = time.time_ns()
    os.kill(process.pid, signal.SIGKILL)
    process.wait(timeout=30)
    with open(bag, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        last = max(m.log_time for _, _, m in reader.iter_messages())
    assert killed_at - last < 1.2e9
    with AnyReader([bag]) as reader:
        assert any(c.topic == "/dem_twin/status" and c.msgcount > 0 for c in reader.connections)


def test_offline_run_records_a_replayable_mcap_and_an_rrd(tmp_path):
    bag, rrd = tmp_path / "offline.mcap", tmp_path / "offline.rrd"
    scene = Path(__file__).resolve().parents[2] / "config" / "scenes" / "demo_transfer.yaml"
    run = subprocess.run(
        [sys.executable, "-m", "dem_twin.cli", "run", str(scene), "--duration", "0.3"]
        + ["--report-every", "0.1", "--record", str(bag), "--rrd", str(rrd)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert rerun_cli("rrd", "verify", str(rrd)).returncode == 0
    assert _replay(bag, tmp_path / "again").returncode == 0
    original, again = grids(bag), grids(tmp_path / "again" / "replay.mcap")
    assert len(original) == 3 and list(original) == list(again)
    for key in original:
        np.testing.assert_array_equal(original[key], again[key])


def _synthetic_window() -> tuple[dict, dict, dict]:
    """A frame, the sink metadata and the microphones of a 4 x 3 x 2 grid with five wall
    patches, from seeded random numbers (float64 where the twin's may be, cast on packing)."""
    rng = np.random.default_rng(22)
    energy = rng.gamma(2.0, 0.5, 24) * (rng.random(24) < 0.5)  # half the cells struck
    normal = rng.normal(size=(5, 3))
    meta = {
        "grid": {"lower": (-0.6, -0.6, -2.0), "cell_size": 0.1, "shape": (4, 3, 2)},
        "patches": {
            "centre": rng.random((5, 3)),
            "normal": normal / np.linalg.norm(normal, axis=1, keepdims=True),
            "area": rng.random(5) * 0.0025,
        },
        "sound_band_hz": [63.0, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0],
    }
    frame = {
        "sensors": {
            "start": 0.5,
            "end": 1.25,
            "window": {
                "impact_energy": energy,
                "impact_count": rng.integers(0, 40, 24, dtype=np.int32),
                "outside_count": np.array([3], np.int32),
            },
        },
        "patches": {
            name: rng.random(5)
            for name in window_messages.WEAR_CHANNELS.values()
            if name is not None
        },
        "sound_levels": {"mic_hood": 91.25, "mic_walkway": -math.inf},
        "sound_levels_a": {"mic_hood": 89.5, "mic_walkway": -math.inf},
        "sound_bands": {"mic_hood": list(80.0 + np.arange(8)), "mic_walkway": [-math.inf] * 8},
    }
    mics = {"mic_hood": (2.0, 0.0, -0.5), "mic_walkway": (-1.5, 1.5, -1.5)}
    return frame, meta, mics


def test_window_messages_without_ros_decode_with_rclpy_to_the_nodes():
    """The ROS-free packing (sinks/window_messages.py), serialized from the .msg files by
    rosbags, decodes with rclpy's typesupport to the messages the node publishes (the same
    dicts made rclpy messages by ros/messages.py's ``to_message``), field for field (grid,
    cloud, wear map, sound levels, status); and to the frame's own numbers."""
    frame, meta, mics = _synthetic_window()
    centres = window_messages.cell_centres(meta)
    node = messages.window(frame, meta, centres, mics, 0.75, 1.25, "chute")
    free = window_messages.window(frame, meta, centres, mics, 0.75, 1.25, "chute")
    fields = {
        "scene": "demo_transfer", "mode": TwinStatus.MODE_OFFLINE, "sim_time": 1.25,
        "real_time_factor": 0.0, "time_step": 3.7e-5, "steps_per_second": 0.0,
        "particle_count": 125, "particle_capacity": 4000, "particle_mass": 21.75,
        "belt_speed": 0.0, "moisture": 0.0, "feed_rate": 0.0, "input_age": math.inf,
        "level": "WARN", "message": "offline: anomaly", "lost_mass": 0.0, "anomaly_count": 2,
        "monitor_level": 1, "monitor_message": "hold-up: mass held rising",
        "acoustic_gain_offset": 0.5, "acoustic_gain_sigma": 0.25,
        "measured_outflow": 180.0, "predicted_outflow": 200.0,
    }  # fmt: skip
    node.append(("status", messages.status(fields, 1.25)))
    free.append(("status", window_messages.status(fields, 1.25)))
    assert (
        [k for k, _ in free]
        == [k for k, _ in node]
        == ["grid", "cloud", "wear", "sound"] + ["status"]
    )
    encoder = CdrEncoder()
    decoded = {}
    for (key, expected), (_, values) in zip(node, free, strict=True):
        topic, kind = window_messages.OUTPUTS[key]
        assert (topic, kind) == (messages.TOPICS[key], type_name(expected))
        decoded[key] = deserialize_message(encoder.encode(kind, values), type(expected))
        assert decoded[key] == expected, key
    grid = decoded["grid"]
    assert (grid.header.stamp.sec, grid.header.stamp.nanosec) == (1, 250_000_000)
    window = frame["sensors"]["window"]
    np.testing.assert_array_equal(grid.energy, window["impact_energy"].astype(np.float32))
    assert grid.impact_count_total == window["impact_count"].sum()
    assert decoded["cloud"].width == np.count_nonzero(window["impact_energy"])
    assert decoded["status"].level == TwinStatus.WARN
    assert decoded["sound"].levels[1].sound_pressure_level == -math.inf
    assert decoded["sound"].levels[0].a_weighted_level == pytest.approx(89.5)
    np.testing.assert_array_equal(decoded["sound"].levels[0].band_levels, 80.0 + np.arange(8))
    assert list(decoded["sound"].levels[0].band_frequencies)[-1] == 8000.0


NO_RCLPY = """
import sys
sys.modules["rclpy"] = None  # any import of rclpy now fails
from dem_twin.cli import main
code = main(sys.argv[1:])
ros = ("rclpy.", "dem_msgs", "mcap_ros2", "dem_twin.ros")
print("loaded:", [m for m in sys.modules if m.startswith(ros)])
sys.exit(code)
"""


def test_offline_recording_needs_no_rclpy_and_decodes_with_it(tmp_path):
    """``dem-twin run --record`` in a process where importing rclpy fails (and which loads no
    dem_msgs, mcap_ros2 or dem_twin.ros): the file is complete (CRCs, statistics), every
    message decodes with rclpy to its channel's type, and the windows' impact counts add up
    to the run's own totals in grids.npz (written by the file sink, not through ROS)."""
    bag, out = tmp_path / "offline.mcap", tmp_path / "run"
    scene = Path(__file__).resolve().parents[2] / "config" / "scenes" / "demo_transfer.yaml"
    run = subprocess.run(
        [sys.executable, "-c", NO_RCLPY, "run", str(scene), "--duration", "0.2"]
        + ["--report-every", "0.1", "--record", str(bag), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert "loaded: []" in run.stdout
    decoded: dict[str, list] = {}
    with open(bag, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        for schema, channel, message in reader.iter_messages():
            package, _, name = schema.name.split("/")
            cls = getattr(importlib.import_module(f"{package}.msg"), name)
            decoded.setdefault(channel.topic, []).append(deserialize_message(message.data, cls))
    assert summary.statistics.message_count == sum(len(v) for v in decoded.values()) == 10
    status = decoded["/dem_twin/status"]
    assert [s.sim_time for s in status] == pytest.approx([0.1, 0.2], abs=1e-4)
    assert {s.mode for s in status} == {TwinStatus.MODE_OFFLINE}
    counts = sum(np.array(g.impact_count, np.int64) for g in decoded["/dem_twin/impact_energy"])
    totals = np.load(out / "grids.npz")["impact_count"].reshape(-1)
    assert counts.sum() > 0
    np.testing.assert_array_equal(counts, totals)


def test_play_drives_a_node_in_another_process(tmp_path):
    """dem-twin play (one process) feeds the demo bag to the node (another); a third, this
    one, sees the node take the bag's values: its ramp ends at 4.0 m/s and 7 wt %."""
    domain = next_domain_id()
    process = start_node(domain, tmp_path, "realtime:=true", "window:=0.1", "publish_rate:=5.0")
    probe = Probe(domain)
    env = ros_env(tmp_path, domain)
    bag = Path(__file__).resolve().parents[2] / "bags" / "demo_inputs.mcap"
    try:
        probe.spin_until(lambda: len(probe.got["status"]) >= 1)
        player = subprocess.Popen(
            [sys.executable, "-m", "dem_twin.cli", "play", str(bag), "--rate", "2"],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        probe.spin_until(lambda: player.poll() is not None)
        probe.spin_until(lambda: probe.got["status"][-1].moisture == pytest.approx(7.0))
        status = probe.got["status"][-1]
        accepted = {
            name: int(
                next(
                    kv.value
                    for s in probe.got["diagnostics"][-1].status
                    if s.name == f"dem_twin: input {name}"
                    for kv in s.values
                    if kv.key == "accepted"
                )
            )
            for name in ("belt_speed", "moisture", "feed_rate")
        }
    finally:
        probe.close()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=60)
    assert player.returncode == 0, player.stdout.read()
    assert status.belt_speed == pytest.approx(4.0) and status.feed_rate == pytest.approx(200.0)
    # 51 each in the bag at 20 Hz; sensor-data QoS keeps the newest 5 while the node steps
    assert all(n > 40 for n in accepted.values()), accepted


def test_replay_through_several_designs_at_once_as_worlds(recording, tmp_path):
    """``--scene`` twice: the recorded inputs through both designs at once, as worlds of one
    solver, each into its own folder with the windows its replay alone gives, cell for cell."""
    bag, _ = recording
    demo = ROOT / "config" / "scenes" / "demo_transfer.yaml"
    smooth = yaml.safe_load(demo.read_text())  # another design: a smoother feed belt
    for mesh in smooth["meshes"]:
        mesh["file"] = str((demo.parent / mesh["file"]).resolve())
    smooth["interactions"][1]["friction"] = 0.5  # lime on the feed belt's rubber, struck first
    smooth["name"] = "demo_smooth_belt"
    other = tmp_path / "demo_smooth_belt.yaml"
    other.write_text(yaml.safe_dump(smooth))
    run = _replay(bag, tmp_path / "both", "--scene", str(demo), "--scene", str(other))
    assert run.returncode == 0, run.stderr
    designs = yaml.safe_load(run.stdout)["designs"]
    assert [d["scene"] for d in designs] == ["demo_transfer", "demo_smooth_belt"]
    alone = _replay(bag, tmp_path / "alone", "--scene", str(other))
    assert alone.returncode == 0, alone.stderr
    # The demo's own replay gives the recorded run's windows (the test above): world 0's are
    # compared with those, world 1's with its replay alone.
    for k, by_itself in enumerate((grids(bag), grids(tmp_path / "alone" / "replay.mcap"))):
        together = grids(Path(designs[k]["recording"]))
        assert list(together) == list(by_itself) and len(together) >= 8
        for key in together:
            np.testing.assert_array_equal(together[key], by_itself[key])
        assert (Path(designs[k]["files"]) / "summary.json").is_file()
    first, second = (grids(Path(d["recording"])) for d in designs)
    assert any(not np.array_equal(first[key], second[key]) for key in first)
