"""The node beside the plant's own sensors, across processes: the blockage demo's alarms in
/diagnostics (raised within the stated delay, none before, cleared after), the hold-up alarms
from the twin's own state, and the wear ledger surviving SIGKILL."""

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float32

from .test_msgs_roundtrip import next_domain_id, ros_env
from .test_node import Probe, start_node
from .test_node_physics import _run, _stop

HERE = Path(__file__).resolve().parent
BLOCKED = (5.0, 7.0)
"""The blockage in bags/plant_blockage.mcap [s] (tools/make_blockage_bag.py)."""
DELAY = 2.5
"""The stated delay [s, simulated] from the blockage to its ERROR in /diagnostics: the hold
(monitor_hold 1 s in the demo) and up to three windows of 0.5 s (the window the blockage
begins in, the one whose mean it first dominates, and the delivery of the measured values
on the ROS clock, which may land them a window late)."""


def test_blockage_demo_raises_its_alarms_in_time_and_clears_them(tmp_path):
    out = tmp_path / "demo"
    # 9 of the bag's 10 s: the alarms clear by 8.5 s (the hold after the belt scale's second)
    command = [
        sys.executable,
        "-m",
        "dem_twin.cli",
        "demo",
        "--bag",
        "blockage",
        "--duration",
        "9",
    ]
    done = subprocess.run(
        [*command, "--out", str(out)],
        env=ros_env(tmp_path, next_domain_id()),
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    summary = json.loads((out / "demo_summary.json").read_text())
    changes = summary["plant_alarms"]
    assert not [c for c in changes if c["level"] != "OK" and c["sim_time_s"] < BLOCKED[0]]
    for entry in ("outflow", "acoustic gain", "sound mic_hood", "sound mic_walkway"):
        mine = [c for c in changes if c["entry"] == f"dem_twin: plant {entry}"]
        raised = [c for c in mine if c["level"] == "ERROR"]
        assert raised, (entry, changes)
        assert BLOCKED[0] < raised[0]["sim_time_s"] <= BLOCKED[0] + DELAY, (entry, raised)
        assert mine[-1]["level"] == "OK" and mine[-1]["sim_time_s"] > BLOCKED[1], (entry, mine)
    outflow = next(c for c in changes if c["entry"] == "dem_twin: plant outflow")
    assert "measured 0.0 t/h" in outflow["message"] or "since t=" in outflow["message"]


def _plant_entry(diagnostics, name):
    for status in diagnostics.status:
        if status.name == f"dem_twin: plant {name}":
            return status
    return None


def test_wet_fines_holding_up_raise_the_hold_up_alarms(tmp_path):
    """Wet fines stay on the plate (tests/ros/test_node_physics.py): at a steady feed the
    held mass and the watched region at the plate grow, and the outflow stops."""
    scene = HERE / "wet_plate.yaml"
    params = ["holdup_warmup:=0.6", "holdup_span:=0.8", "monitor_hold:=0.2"]
    params += ["measured_outflow_topic:=/plant/outflow", "monitor_warmup:=0.6"]
    process, probe = _run(tmp_path, f"scene:={scene}", "window:=0.1", *params)
    scale = probe.node.create_publisher(Float32, "/plant/outflow", qos_profile_sensor_data)
    try:
        wet = probe.got["status"]
        probe.send_until("moisture", 10.0, lambda: wet and wet[-1].moisture == 10.0)
        for bad in (math.nan, math.inf, -5.0, 1e9):  # a belt scale gone wrong
            scale.publish(Float32(data=bad))
            probe.spin_for(0.1)
        end = max(2.0, wet[-1].sim_time + 2.0)  # a wet batch landed and judged (below)
        probe.spin_until(lambda: probe.got["status"][-1].sim_time >= end, timeout=120)
        every = list(probe.got["diagnostics"])
    finally:
        _stop(process, probe)
    log = process.stdout.read()

    def raised(name, level):
        # Raised at some window: the feeder drops its material in batches about 1.2 s apart
        # and a window is judged only where its 0.8 s span holds one, so between batches a
        # level falls back to OK ("not judged") after its hold; which window the run ends on
        # is set by the processes' pace.
        return any(getattr(_plant_entry(m, name), "level", None) == level for m in every)

    assert raised("hold-up", b"\x01"), every[-1]
    assert raised("region plate", b"\x01")
    assert raised("outflow balance", b"\x02")
    last = every[-1]
    # The bad readings were refused (logged), never compared: the twin runs on.
    assert "measured outflow nan rejected" in log and process.returncode == 0
    assert "no measured value (never)" in _plant_entry(last, "outflow").message


def _ledger(path: Path):
    """(watched s, depth mm) of a ledger file; every read must succeed (it is replaced
    whole, never written in place)."""
    with np.load(path) as data:
        return json.loads(str(data["header"]))["watched_s"], np.array(data["depth_mm"])


def test_the_wear_ledger_survives_sigkill_and_the_next_run_adds_to_it(tmp_path):
    ledger = tmp_path / "wear_ledger.npz"
    params = ("realtime:=false", "window:=0.25", f"wear_ledger:={ledger}",
              "wear_ledger_period:=1.0")  # fmt: skip
    domain = next_domain_id()
    first = start_node(domain, tmp_path, *params)
    try:
        deadline = time.monotonic() + 180
        watched = 0.0
        while watched < 1.0:  # simulated seconds of wear saved
            assert time.monotonic() < deadline and first.poll() is None
            time.sleep(0.2)
            if ledger.exists():
                watched, depth = _ledger(ledger)
        first.send_signal(signal.SIGKILL)
        first.wait(timeout=30)
    finally:
        if first.poll() is None:
            first.kill()
    killed_watched, killed_depth = _ledger(ledger)
    assert killed_watched >= watched and killed_depth.max() > 0.0
    second = start_node(domain, tmp_path, *params)
    probe = Probe(domain)
    try:
        probe.spin_until(lambda: _ledger(ledger)[0] > killed_watched + 0.5, timeout=180)
    finally:
        probe.close()
        second.send_signal(signal.SIGINT)
        log = second.communicate(timeout=60)[0]
    assert f"wear ledger {ledger}: continued" in log, log[-3000:]
    later_watched, later_depth = _ledger(ledger)
    assert later_watched > killed_watched + 0.5
    assert np.all(later_depth >= killed_depth) and later_depth.sum() > killed_depth.sum()
