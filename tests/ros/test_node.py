"""The dem_twin node in its own process, seen from this one over Fast DDS: what it publishes
and when, how it treats bad inputs and parameter changes, its lifecycle, and its shutdown on
SIGINT and SIGTERM.

References: the scene's own numbers (microphone names, grid shape), the windows' arithmetic
(stamps are the simulated instants the outputs describe: window ends, back to back), and the
grid message itself (its cloud must hold exactly its struck cells and their energy).
"""

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from mcap.reader import make_reader
from rcl_interfaces.srv import SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float32

from dem_msgs.msg import ImpactEnergyGrid, SoundLevels, TwinStatus

from ..sinks.test_rerun_view import rerun_cli
from .test_msgs_roundtrip import next_domain_id, ros_env

ROOT = Path(__file__).resolve().parents[2]
PARAMS = ROOT / "config" / "dem_twin.params.yaml"
WINDOW = 0.02
TIMEOUT = 60.0


def start_node(domain: int, tmp_path, *params: str, remaps=()) -> subprocess.Popen:
    command = [sys.executable, "-m", "dem_twin.ros.node", "--ros-args"]
    command += ["--params-file", str(PARAMS)]
    for p in params:
        command += ["-p", p]
    for r in remaps:
        command += ["-r", r]
    return subprocess.Popen(
        command,
        env=ros_env(tmp_path, domain),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def output_until(process: subprocess.Popen, text: str, timeout: float = TIMEOUT) -> str:
    """A node's output until a line holds ``text`` (or it ends, or ``timeout``), then the
    rest after SIGINT."""
    end = time.monotonic() + timeout
    output = ""
    while text not in output and time.monotonic() < end:
        line = process.stdout.readline()
        if not line:
            break
        output += line
    process.send_signal(signal.SIGINT)
    rest, _ = process.communicate(timeout=60)
    return output + rest


class Probe:
    """A node in this process that records everything the twin publishes."""

    def __init__(self, domain: int):
        self.domain = domain
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = Node("probe", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        keys = ("grid", "cloud", "wear", "sound", "status", "diagnostics", "clock")
        self.got = {k: [] for k in keys}
        for key, kind, topic in (
            ("grid", ImpactEnergyGrid, "/dem_twin/impact_energy"),
            ("cloud", PointCloud2, "/dem_twin/impact_energy/cloud"),
            ("wear", PointCloud2, "/dem_twin/wear_map"),
            ("sound", SoundLevels, "/dem_twin/sound_levels"),
            ("status", TwinStatus, "/dem_twin/status"),
            ("diagnostics", DiagnosticArray, "/diagnostics"),
            ("clock", Clock, "/clock"),
        ):
            self.node.create_subscription(kind, topic, self.got[key].append, 100)
        self.inputs = {
            name: self.node.create_publisher(Float32, name, qos_profile_sensor_data)
            for name in ("belt_speed", "moisture", "feed_rate")
        }

    def spin_until(self, condition, timeout: float = TIMEOUT) -> None:
        end = time.monotonic() + timeout
        while not condition():
            assert time.monotonic() < end, "timed out waiting for the node"
            self.executor.spin_once(timeout_sec=0.05)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)

    def send_until(self, name: str, value: float, confirmed, timeout: float = TIMEOUT) -> None:
        """Publish an input every 0.1 s until ``confirmed()``, as a plant sends its values
        periodically: sensor-data QoS is best effort, and the node may match this publisher
        a moment after this side sees its subscription."""
        end = time.monotonic() + timeout
        while not confirmed():
            assert time.monotonic() < end, f"{name} {value} never confirmed"
            self.inputs[name].publish(Float32(data=value))
            self.spin_for(0.1)

    def rejected(self, name: str) -> int:
        """Rejections of an input in the latest diagnostics (-1 before any)."""
        d = self.got["diagnostics"]
        return int(_input_status(d[-1], name)["rejected"]) if d else -1

    def call(self, service_type, name: str, request):
        client = self.node.create_client(service_type, name)
        assert client.wait_for_service(timeout_sec=TIMEOUT)
        future = client.call_async(request)
        self.spin_until(future.done)
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _key(msg) -> tuple[int, int]:
    return msg.header.stamp.sec, msg.header.stamp.nanosec


def _input_status(diagnostics: DiagnosticArray, name: str) -> dict:
    for s in diagnostics.status:
        if s.name == f"dem_twin: input {name}":
            return {kv.key: kv.value for kv in s.values} | {"level": s.level[0]}
    raise KeyError(name)


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    """One node, as fast as possible (publishing /clock), and a probe beside it."""
    tmp_path = tmp_path_factory.mktemp("node")
    domain = next_domain_id()
    process = start_node(
        domain, tmp_path, "realtime:=false", f"window:={WINDOW}", "publish_rate:=5.0"
    )
    probe = Probe(domain)
    yield process, probe
    probe.close()
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)


def test_outputs_describe_back_to_back_windows_in_simulated_time(twin):
    process, probe = twin
    probe.spin_until(lambda: len(probe.got["grid"]) >= 4 and len(probe.got["diagnostics"]) >= 2)
    grids = probe.got["grid"][:4]
    ends = np.array([_seconds(g.header.stamp) for g in grids])
    durations = np.array([g.window_duration for g in grids])
    # Each window starts where the one before ended; the first starts after configure's step.
    np.testing.assert_allclose(ends[1:] - durations[1:], ends[:-1], atol=1e-9)
    assert durations[0] == pytest.approx(WINDOW, rel=0.01)
    # /clock publishes the simulated time the stamps are in (topics are not ordered with one
    # another: the clock may arrive a little after the grid).
    probe.spin_until(lambda: _seconds(probe.got["clock"][-1].clock) >= ends[-1] - 1e-9)
    clock = [_seconds(c.clock) for c in probe.got["clock"]]
    assert np.all(np.diff(clock) >= 0)

    # A window whose grid, cloud and sound levels have all arrived.
    def common():
        keys = [{_key(m) for m in probe.got[k]} for k in ("grid", "cloud", "wear", "sound")]
        return set.intersection(*keys)

    probe.spin_until(common)
    key = min(common())
    g = next(m for m in probe.got["grid"] if _key(m) == key)
    assert (g.nx, g.ny, g.nz) == (18, 32, 24)  # the demo scene's grid: 1.8 x 3.2 x 2.4 m / 0.1
    assert g.header.frame_id == "chute"
    energy = np.frombuffer(g.energy, np.float32)
    assert g.energy_total == pytest.approx(energy.sum(dtype=np.float64), rel=1e-6)
    assert g.impact_count_total == np.frombuffer(g.impact_count, np.uint32).sum()
    # The cloud of the same window holds exactly the struck cells, with their energies.
    cloud = next(m for m in probe.got["cloud"] if _key(m) == key)
    names = [f.name for f in cloud.fields]
    points = np.frombuffer(cloud.data, np.dtype([(n, "<f4") for n in names]))
    assert names == ["x", "y", "z", "energy"] and cloud.width == np.count_nonzero(energy)
    np.testing.assert_allclose(np.sort(points["energy"]), np.sort(energy[energy > 0]))
    # The wear map of the same window: one point per wall patch; the energy it took is that
    # of the grid's impacts on meshes and belts (the grid also holds the pulley's).
    probe.spin_until(lambda: any(m.energy_total > 0 for m in probe.got["grid"]
                                 if _key(m) in common()))  # fmt: skip
    struck = max((m for m in probe.got["grid"] if _key(m) in common()),
                 key=lambda m: m.energy_total)  # fmt: skip
    wear = next(m for m in probe.got["wear"] if _key(m) == _key(struck))
    names = [f.name for f in wear.fields]
    patches = np.frombuffer(wear.data, np.dtype([(n, "<f4") for n in names]))
    assert names[:3] == ["x", "y", "z"] and {"area", "impact_power", "wear_rate"} <= set(names)
    on_patches = float(np.sum(patches["impact_power"].astype(float) * patches["area"]))
    on_patches *= struck.window_duration
    assert 0 < on_patches <= struck.energy_total * (1 + 1e-5)
    assert np.all(patches["area"] > 0)
    sound = next(m for m in probe.got["sound"] if _key(m) == key)
    assert [lv.name for lv in sound.levels] == ["mic_hood", "mic_walkway"]
    status = probe.got["status"][-1]
    assert status.scene == "demo_transfer" and status.mode == TwinStatus.MODE_OFFLINE
    assert status.particle_capacity == 4000 and status.time_step > 0
    assert process.poll() is None


def test_bad_inputs_are_rejected_counted_and_the_last_good_value_kept(twin):
    _, probe = twin

    def in_force(value):
        return lambda: (
            probe.got["diagnostics"]
            and float(_input_status(probe.got["diagnostics"][-1], "belt_speed")["value"])
            == pytest.approx(value)
        )

    probe.send_until("belt_speed", 3.6, in_force(3.6))
    for value in [math.nan, math.inf, -1.0, 1e9]:
        before = probe.rejected("belt_speed")
        probe.inputs["belt_speed"].publish(Float32(data=value))
        probe.spin_until(lambda before=before: probe.rejected("belt_speed") == before + 1)
        assert in_force(3.6)()  # the last good value stays in force
        assert (
            "belt_speed"
            in _input_status(probe.got["diagnostics"][-1], "belt_speed")["last_rejection"]
        )
    probe.spin_until(lambda: probe.got["status"][-1].belt_speed == pytest.approx(3.6))
    probe.send_until("moisture", 40.0, lambda: probe.rejected("moisture") >= 1)  # above 10 wt %
    assert probe.got["status"][-1].moisture == pytest.approx(4.0)  # the scene's, still


def test_parameter_changes_are_validated(twin):
    _, probe = twin
    request = SetParameters.Request(
        parameters=[
            Parameter("publish_rate", value=500.0).to_parameter_msg(),  # range 0.1-50
            Parameter("device", value="gpu0").to_parameter_msg(),
            Parameter("belt_speed_range", value=[5.0, 1.0]).to_parameter_msg(),
            Parameter("feed_rate_range", value=[0.0, 800.0]).to_parameter_msg(),
        ]
    )
    results = probe.call(SetParameters, "/dem_twin/set_parameters", request).results
    assert [r.successful for r in results] == [False, False, False, True]
    assert "low 5.0 > high 1.0" in results[2].reason
    probe.send_until("feed_rate", 900.0, lambda: probe.rejected("feed_rate") >= 1)  # > 800 now


def test_an_input_that_stops_arriving_is_flagged_stale(twin):
    _, probe = twin
    request = SetParameters.Request(
        parameters=[Parameter("input_timeout", value=0.5).to_parameter_msg()]
    )
    assert probe.call(SetParameters, "/dem_twin/set_parameters", request).results[0].successful

    def feed(key):
        d = probe.got["diagnostics"]
        return _input_status(d[-1], "feed_rate")[key] if d else None

    def entry():
        return next(s for s in probe.got["diagnostics"][-1].status if s.name.endswith("feed_rate"))

    probe.send_until("feed_rate", 250.0, lambda: feed("value") == "250")
    # The last test's repeated 900s may still be counted as a rejection (WARN) in a window
    # after this value took; the stale warning is the one that comes and stays.
    probe.spin_until(lambda: entry().message.startswith("stale"))  # half a second after
    assert feed("level") == 1  # WARN
    assert float(feed("age_s")) > 0.5
    assert probe.got["status"][-1].feed_rate == pytest.approx(250.0)  # still in force
    request.parameters[0] = Parameter("input_timeout", value=5.0).to_parameter_msg()
    probe.call(SetParameters, "/dem_twin/set_parameters", request)


def test_lifecycle_pauses_and_resumes(twin):
    process, probe = twin
    state = probe.call(GetState, "/dem_twin/get_state", GetState.Request()).current_state
    assert state.label == "active"
    change = ChangeState.Request(transition=Transition(id=Transition.TRANSITION_DEACTIVATE))
    assert probe.call(ChangeState, "/dem_twin/change_state", change).success
    probe.spin_for(0.5)  # messages already in flight
    count = len(probe.got["grid"])
    probe.spin_for(1.5)
    assert len(probe.got["grid"]) == count  # paused: no windows
    change = ChangeState.Request(transition=Transition(id=Transition.TRANSITION_ACTIVATE))
    assert probe.call(ChangeState, "/dem_twin/change_state", change).success
    probe.spin_until(lambda: len(probe.got["grid"]) > count + 1)
    assert process.poll() is None


def test_params_file_lists_the_declared_defaults():
    from dem_twin.ros.parameters import PARAMETERS

    listed = yaml.safe_load(PARAMS.read_text())["dem_twin"]["ros__parameters"]
    assert listed == {name: spec[1] for name, spec in PARAMETERS.items()}


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signals_shut_the_node_down_cleanly_and_flush_recordings(tmp_path, sig):
    domain = next_domain_id()
    record, rrd = tmp_path / "record", tmp_path / "view.rrd"
    process = start_node(
        domain,
        tmp_path,
        "realtime:=false",
        "window:=0.02",
        f"record_dir:={record}",
        f"view_rrd:={rrd}",
        "record:=true",
        f"record_path:={tmp_path / 'run.mcap'}",
    )
    probe = Probe(domain)
    try:
        probe.spin_until(lambda: len(probe.got["grid"]) >= 3)
    finally:
        probe.close()
    process.send_signal(sig)
    output, _ = process.communicate(timeout=60)
    assert process.returncode == 0, output
    assert "Traceback" not in output
    summary = json.loads((record / "summary.json").read_text())
    assert summary["scene"] == "demo_transfer" and summary["frames"] >= 3
    assert (record / "grids.npz").is_file() and (record / "energy_map.png").is_file()
    verify = rerun_cli("rrd", "verify", str(rrd))
    assert verify.returncode == 0, verify.stdout + verify.stderr
    with open(tmp_path / "run.mcap", "rb") as f:  # finished: the rosbag2 record is written last
        reader = make_reader(f, validate_crcs=True)
        assert "rosbag2" in {m.name for m in reader.iter_metadata()}
        assert reader.get_summary().statistics.message_count > 0


def test_live_mode_reports_its_real_time_factor_honestly(tmp_path):
    """In real time on a CPU that cannot keep up, the reported factor matches the simulated
    time the probe sees pass per wall second, and the status says so. Also: a remapped input
    topic, and particles as a point cloud."""
    domain = next_domain_id()
    process = start_node(
        domain,
        tmp_path,
        "realtime:=true",
        "window:=0.05",
        "publish_rate:=2.0",
        "particles_rate:=2.0",
        remaps=["belt_speed:=/plant/conveyor_633/speed"],
    )
    probe = Probe(domain)
    particles = []
    probe.node.create_subscription(PointCloud2, "/dem_twin/particles", particles.append, 10)
    remapped = probe.node.create_publisher(Float32, "/plant/conveyor_633/speed", 10)
    try:
        probe.spin_until(lambda: len(probe.got["status"]) >= 2)
        first, t0 = probe.got["status"][-1], time.monotonic()
        probe.spin_until(lambda: len(probe.got["status"]) >= 8 and particles)
        last, t1 = probe.got["status"][-1], time.monotonic()
        assert remapped.get_subscription_count() == 1
        assert probe.inputs["belt_speed"].get_subscription_count() == 0
    finally:
        probe.close()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)
    seen = (last.sim_time - first.sim_time) / (t1 - t0)
    reported = np.mean([s.real_time_factor for s in probe.got["status"][2:8]])
    assert reported == pytest.approx(seen, rel=0.3)
    assert last.mode == TwinStatus.MODE_LIVE
    if reported < 0.95:
        assert last.level == TwinStatus.WARN and "real-time factor" in last.message
    # Live stamps are ROS (wall) times: near now, never ahead of it.
    assert abs(_seconds(last.header.stamp) - time.time()) < 30.0
    cloud = particles[-1]
    assert [f.name for f in cloud.fields] == ["x", "y", "z", "radius", "speed"]
    points = np.frombuffer(cloud.data, np.dtype([(f.name, "<f4") for f in cloud.fields]))
    assert cloud.width == len(points) > 0
    assert np.all((points["radius"] >= 0.015) & (points["radius"] <= 0.035))  # the feed's sizes


def test_input_fuzz_bursts_and_wrong_types_leave_the_node_running(twin):
    """Every input topic fuzzed: a 1 kHz burst of 300 bad values (NaN, +-inf, negative,
    huge) and a message of the wrong type on the same topic. The node stays up and keeps
    publishing; it counts a rejection for each bad value it receives (best-effort sensor QoS
    may drop part of a burst, never more than was sent) and keeps the last good value."""
    from std_msgs.msg import String

    process, probe = twin
    good = {"belt_speed": 3.3, "moisture": 5.0, "feed_rate": 150.0}
    bad = [math.nan, math.inf, -math.inf, -5.0, 3.0e38]

    def value(name):
        d = probe.got["diagnostics"]
        return float(_input_status(d[-1], name)["value"]) if d else math.nan

    for name, v in good.items():
        probe.send_until(name, v, lambda n=name, v=v: value(n) == pytest.approx(v))
    # Another participant (one may not hold two types on a topic) sends the wrong type.
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=probe.domain)
    liar = Node("liar", context=context)
    wrong = liar.create_publisher(String, "belt_speed", qos_profile_sensor_data)
    for name in good:
        before = probe.rejected(name)
        for k in range(300):
            probe.inputs[name].publish(Float32(data=bad[k % len(bad)]))
            wrong.publish(String(data="3.0"))
            time.sleep(0.001)
            if k % 50 == 0:
                probe.executor.spin_once(timeout_sec=0)
        probe.spin_until(lambda n=name, b=before: probe.rejected(n) > b)
        probe.spin_for(1.0)  # the rest of the burst, and fresh diagnostics
        assert 0 < probe.rejected(name) - before <= 300
        assert value(name) == pytest.approx(good[name])  # the last good value stays
    liar.destroy_node()
    rclpy.shutdown(context=context)
    assert process.poll() is None
    seen = len(probe.got["status"])
    probe.spin_until(lambda: len(probe.got["status"]) > seen)  # still publishing


def test_lost_particles_turn_the_twin_warn_where_a_user_looks(tmp_path):
    """A plate whose fines slide off the end of the domain: the anomalies entry of
    /diagnostics and the twin's status turn WARN, saying how much left, through which face of
    the domain and from which wall, and the node's log and the rerun log carry the warning."""
    domain = next_domain_id()
    rrd = tmp_path / "view.rrd"
    scene = Path(__file__).parent / "leaky_plate.yaml"
    process = start_node(
        domain, tmp_path, f"scene:={scene}", "realtime:=false", "window:=0.05",
        "publish_rate:=5.0", f"view_rrd:={rrd}",
    )  # fmt: skip
    probe = Probe(domain)

    def anomalies():
        for d in reversed(probe.got["diagnostics"]):
            for s in d.status:
                if s.name == "dem_twin: anomalies":
                    return s
        return None

    try:
        probe.spin_until(lambda: anomalies() is not None and anomalies().level[0] == 1)
        entry = anomalies()
        values = {kv.key: kv.value for kv in entry.values}
        assert "left the domain (through x-" in entry.message
        assert float(values["lost_kg"]) > 0 and int(values["lost_particles"]) > 0
        lost = float(values["lost_kg"])  # values are printed to 6 significant digits
        assert float(values["lost_kg_by_domain_face.x-"]) == pytest.approx(lost, rel=1e-4)
        by_wall = {k: float(v) for k, v in values.items() if k.startswith("lost_kg_by_last_wall.")}
        assert sum(by_wall.values()) == pytest.approx(lost, rel=1e-4)
        assert by_wall["lost_kg_by_last_wall.plate"] > 0.5 * lost  # most slid off the plate
        probe.spin_until(lambda: probe.got["status"][-1].level == TwinStatus.WARN)
        assert "left the domain" in probe.got["status"][-1].message
    except BaseException:
        process.kill()  # a failed check leaves no node running
        raise
    finally:
        probe.close()
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=60)
    assert process.returncode == 0, output
    assert "anomaly: " in output and "left the domain" in output  # the node's own log
    printed = rerun_cli("rrd", "print", "-vvv", str(rrd)).stdout
    assert "anomaly: " in printed and "left the domain" in printed
