"""``dem-twin demo``: the live twin end to end on this machine.

Starts the node (``dem_twin.ros.node``, its own process) on the demo transfer scene, plays
bags/demo_inputs.mcap into it (a feed-belt speed ramp and a moisture step, as the plant would
send them), listens to what the node publishes, and prints where the impact energy went, the
sound levels and the real-time factor. The node runs as fast as the device allows and
publishes /clock; the inputs are played on that clock, so each reaches the twin at the
simulated instant it was recorded at whatever the device's speed. ``--bag designs`` runs the
633 chute as built and its two curved-insert options live together, as worlds of one solver
under the same inputs, and prints each design's figures and their spread.
"""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile

from dem_msgs.msg import ImpactEnergyGrid, SoundLevels, TwinStatus

from ..core import grid_cells
from ..health import closing_lines
from ..resources import shipped_file
from .bag import utc_stamp
from .messages import seconds_of
from .play import Player

WINDOW = 0.5
"""Accumulation window of the demo's grids and sound levels [s]."""
PLANT_PARAMS = [
    "measured_sound_topic:=/plant/sound/{mic}",
    "measured_outflow_topic:=/plant/outflow",
    "monitor_hold:=1.0",
    "publish_rate:=5.0",
]
"""The node's parameters for the plant's own sensors (tools/make_blockage_bag.py)."""
DESIGNS = ("chute_633.yaml", "chute_633_option1.yaml", "chute_633_option2.yaml")
"""The designs the ``designs`` scenario runs as worlds: as built, options 1 and 2."""
SCENARIOS = {
    "inputs": ("bags/demo_inputs.mcap", [], 5.0),
    "plant": ("bags/plant_normal.mcap", PLANT_PARAMS, 10.0),
    "blockage": ("bags/plant_blockage.mcap", PLANT_PARAMS, 10.0),
    "designs": (
        "bags/demo_inputs.mcap",
        [f"scene:={DESIGNS[0]}", f"worlds:=[{', '.join(DESIGNS[1:])}]"],
        2.0,
    ),
}
"""What the demo plays (bag, the node's extra parameters, the simulated span [s]): the demo's
inputs; the plant's inputs with its sound level meters and belt scale, normal; the same with
the chute blocked from 5 to 7 s (tools/make_blockage_bag.py); and the demo's inputs into the
633 designs as worlds (their first 2 s: 68 s on one CPU core, BENCHMARKS.md)."""


class Monitor(Node):
    """Collects the node's grids, sound levels and status."""

    def __init__(self, worlds: int = 1, **kwargs):
        super().__init__(
            "dem_twin_demo", parameter_overrides=[Parameter("use_sim_time", value=True)], **kwargs
        )
        self.grids, self.sounds, self.status, self.rtf = [], [], None, []
        self.statuses: list[TwinStatus] = []
        # Transient local, as the node offers: the windows published before this node was
        # matched arrive too (the node runs as fast as it can from its start).
        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.create_subscription(
            ImpactEnergyGrid, "/dem_twin/impact_energy", self.grids.append, latched
        )
        self.create_subscription(
            SoundLevels, "/dem_twin/sound_levels", self.sounds.append, latched
        )
        self.world_grids = {k: [] for k in range(1, worlds)}
        self.world_sounds = {k: [] for k in range(1, worlds)}
        """The other worlds' grids and sound levels (``worlds`` parameter)."""
        self.spreads: list[ImpactEnergyGrid] = []
        """The worlds' spread of each window's grid (~/ensemble/spread/impact_energy)."""
        for k in self.world_grids:
            topic = f"/dem_twin/world_{k}/"
            self.create_subscription(
                ImpactEnergyGrid, topic + "impact_energy", self.world_grids[k].append, latched
            )
            self.create_subscription(
                SoundLevels, topic + "sound_levels", self.world_sounds[k].append, latched
            )
        if worlds > 1:
            topic = "/dem_twin/ensemble/spread/impact_energy"
            self.create_subscription(ImpactEnergyGrid, topic, self.spreads.append, latched)
        self.create_subscription(TwinStatus, "/dem_twin/status", self._on_status, 10)
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 50)
        self.alarms: list[dict] = []
        """Each change of a plant entry's level in /diagnostics ("dem_twin: plant ..."):
        simulated time [s], entry, level, message."""
        self.levels: list[list] = []
        """[simulated time s, monitor level] at each change of TwinStatus.monitor_level."""
        self._plant: dict[str, int] = {}

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for entry in msg.status:
            level = entry.level[0] if isinstance(entry.level, bytes) else int(entry.level)
            if (
                entry.name.startswith("dem_twin: plant")
                and self._plant.get(entry.name, 0) != level
            ):
                self._plant[entry.name] = level
                t = seconds_of(msg.header.stamp)
                name = {0: "OK", 1: "WARN", 2: "ERROR"}.get(level, str(level))
                self.alarms.append({"sim_time_s": round(t, 3), "entry": entry.name,
                                    "level": name, "message": entry.message})  # fmt: skip
                print(f"t {t:5.2f} s | {entry.name}: {name}: {entry.message}", flush=True)

    def _on_status(self, msg: TwinStatus) -> None:
        self.status = msg
        self.statuses.append(msg)
        self.rtf.append(msg.real_time_factor)
        if not self.levels or self.levels[-1][1] != msg.monitor_level:
            self.levels.append([round(msg.sim_time, 3), int(msg.monitor_level)])
        print(
            f"t {msg.sim_time:5.2f} s | {msg.particle_count:5d} particles "
            f"({msg.particle_mass:6.1f} kg) | belt {msg.belt_speed:.2f} m/s | "
            f"moisture {msg.moisture:.1f} % | {msg.steps_per_second:6.0f} steps/s | "
            f"RTF {msg.real_time_factor:.3f}",
            flush=True,
        )


def _within(messages: list, duration: float) -> list:
    """The windows that end within ``duration`` simulated seconds (a window ends at a whole
    step, within half a window of its mark)."""
    kept = [m for m in messages if seconds_of(m.header.stamp) < duration + 0.5 * m.window_duration]
    return kept or messages[:1]


def _leq(per_window: dict) -> dict:
    """Each microphone's equivalent level [dB] over its windows' levels."""
    return {
        name: round(10 * math.log10(np.mean(10 ** (np.array(v) / 10))), 1)
        for name, v in per_window.items()
    }


def _design(grids: list, sounds: list, duration: float) -> dict:
    """One world's impact energy, impacts and A-weighted levels over the run."""
    grids, a_levels = _within(grids, duration), {}
    for msg in _within(sounds, duration):
        for level in msg.levels:
            a_levels.setdefault(level.name, []).append(level.a_weighted_level)
    return {
        "impact_energy_J": round(float(sum(m.energy_total for m in grids)), 1),
        "impacts": int(sum(m.impact_count_total for m in grids)),
        "sound_level_dBA": _leq(a_levels),
        "windows": len(grids),
    }


def summarise(monitor: Monitor, wall: float, duration: float = math.inf) -> dict:
    """Where the impact energy went (the hottest cells), levels and speed, from the messages
    of the windows that end within ``duration`` simulated seconds (the node runs on, as fast
    as it can, while the demo waits for the bag's last inputs to be played); with worlds,
    each world's figures too."""

    def within(messages):
        return _within(messages, duration)

    grids = within(monitor.grids)
    if not grids:
        return {"error": "no impact-energy grid received"}
    energy = np.sum([np.frombuffer(g.energy, np.float32) for g in grids], axis=0)
    g = grids[-1]
    total = float(sum(m.energy_total for m in grids))
    hot = np.argsort(energy)[::-1][:3]
    cells = []
    centres = grid_cells.cell_centres(
        (g.origin.x, g.origin.y, g.origin.z), g.cell_size, (g.nx, g.ny, g.nz)
    )
    for k in hot[energy[hot] > 0]:
        centre = centres[k]
        cells.append(
            {
                "centre_m": [round(float(c), 3) for c in centre],
                "energy_J": round(float(energy[k]), 2),
                "share": round(float(energy[k]) / total, 3) if total > 0 else 0.0,
            }
        )
    levels, a_levels = {}, {}
    for msg in within(monitor.sounds):
        for level in msg.levels:
            levels.setdefault(level.name, []).append(level.sound_pressure_level)
            a_levels.setdefault(level.name, []).append(level.a_weighted_level)

    sim = seconds_of(grids[-1].header.stamp)
    # The state at the end of the last window: the node runs on while the demo stops
    # listening, so later statuses describe simulated time past the summary's.
    s = next((m for m in reversed(monitor.statuses) if m.sim_time <= sim + 1e-6), monitor.status)
    return {
        "scene": s.scene if s else None,
        "simulated_s": round(sim, 3),
        "wall_s": round(wall, 1),
        "real_time_factor": round(sim / wall, 4),
        "node_real_time_factor": round(float(np.mean(monitor.rtf)), 4) if monitor.rtf else None,
        "windows": len(grids),
        "impact_energy_J": round(total, 1),
        "impacts": int(sum(m.impact_count_total for m in grids)),
        "hottest_cells": cells,
        "sound_level_dB": _leq(levels),
        "sound_level_dBA": _leq(a_levels),
        "particles": s.particle_count if s else None,
        "anomaly_count": s.anomaly_count if s else None,
        "lost_kg": round(s.lost_mass, 4) if s else None,
        "inputs_in_force": {
            "belt_speed_m_s": round(s.belt_speed, 3),
            "moisture_wt_pct": round(s.moisture, 3),
            "feed_rate_t_h": round(s.feed_rate, 1),
        }
        if s
        else None,
        **_worlds(monitor, duration),
    }


def _worlds(monitor: Monitor, duration: float) -> dict:
    """Each world's figures (world 0 first) and the worlds' mean spread a window."""
    if not monitor.world_grids:
        return {}
    designs = [_design(monitor.grids, monitor.sounds, duration)]
    for k, grids in monitor.world_grids.items():
        designs.append(_design(grids, monitor.world_sounds[k], duration))
    spreads = _within(monitor.spreads, duration)
    return {
        "worlds": designs,
        "window_spread_J": round(float(np.mean([m.energy_total for m in spreads])), 2)
        if spreads
        else None,
    }


def report(s: dict) -> str:
    """The summary as a few lines for people."""
    if "error" in s:
        return f"demo failed: {s['error']}"
    inputs = s["inputs_in_force"] or {}
    lines = [
        f"demo: {s['scene']}, {s['simulated_s']:.2f} s simulated in {s['wall_s']:.0f} s on "
        f"{s['device']} (real-time factor {s['real_time_factor']:.3f} with start-up, "
        f"{s['node_real_time_factor']:.3f} while stepping)",
        f"  impact energy on the walls: {s['impact_energy_J']:.0f} J in {s['impacts']} impacts "
        f"over {s['windows']} windows; hottest cells:",
    ]
    for c in s["hottest_cells"]:
        x, y, z = c["centre_m"]
        lines.append(
            f"    ({x:+.2f}, {y:+.2f}, {z:+.2f}) m: {c['energy_J']:.1f} J "
            f"({100 * c['share']:.1f} %)"
        )
    levels = ", ".join(
        f"{name} {db:.1f} dB, {s['sound_level_dBA'][name]:.1f} dB(A)"
        for name, db in s["sound_level_dB"].items()
    )
    lines.append(f"  sound levels (Leq over the run): {levels}")
    lines.append(
        f"  inputs in force at the end: belt {inputs.get('belt_speed_m_s')} m/s, moisture "
        f"{inputs.get('moisture_wt_pct')} wt %, feed {inputs.get('feed_rate_t_h')} t/h "
        f"({s['inputs_played']} messages played from the bag)"
    )
    lines.append(
        f"  files in {s['files']['directory']}: the recording demo.mcap (replay it with "
        f"dem-twin replay), the viewer's demo.rrd (rerun demo.rrd), maps, grids, node.log"
    )
    names = s.get("world_scenes") or []
    for k, w in enumerate(s.get("worlds", [])):
        levels = ", ".join(f"{n} {db:.1f} dB(A)" for n, db in w["sound_level_dBA"].items())
        name = names[k] if k < len(names) else f"world {k}"
        lines.append(
            f"  world {k} ({name}): {w['impact_energy_J']:.0f} J in {w['impacts']} impacts "
            f"over {w['windows']} windows; {levels}"
        )
    if s.get("worlds"):
        lines.append(
            f"  the worlds' spread of a window's impact energy: {s['window_spread_J']} J "
            "(~/ensemble/spread/impact_energy)"
        )
    for a in s.get("plant_alarms", []):
        lines.append(f"  t {a['sim_time_s']:.2f} s: {a['entry']} {a['level']}: {a['message']}")
    if s.get("scenario", "inputs") != "inputs" and not s.get("plant_alarms"):
        lines.append("  plant alarms: none (the twin agrees with the plant's sensors)")
    lines += closing_lines(s.get("anomaly_warnings") or [])
    return "\n".join(lines)


def run(
    duration: float | None, device: str, out: Path | None = None, scenario: str = "inputs"
) -> int:
    """Run the demo on a ``SCENARIOS`` bag, or on a bag file made like the plant's (its
    sensors too; ``duration`` then required), for ``duration`` simulated seconds (default the
    bag's); its files (the node's record, its log, the summary) go to ``out`` (default
    bags/demo_<UTC time>/ under the working directory)."""
    bag, extra, span = SCENARIOS.get(scenario, (scenario, PLANT_PARAMS, None))
    duration = span if duration is None else duration
    if duration is None:
        raise ValueError(f"dem-twin demo --bag {scenario}: give --duration for a bag file")
    out = Path(out) if out is not None else Path.cwd() / "bags" / f"demo_{utc_stamp()}"
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    env.pop("ROS_LOCALHOST_ONLY", None)
    os.environ.update(env)
    command = [
        sys.executable, "-m", "dem_twin.ros.node", "--ros-args",
        "-p", "realtime:=false", "-p", f"window:={WINDOW}", "-p", f"device:={device}",
        "-p", "publish_rate:=1.0", "-p", f"record_dir:={out}",
        "-p", "record:=true", "-p", f"record_path:={out / 'demo.mcap'}",
        "-p", f"view_rrd:={out / 'demo.rrd'}", "-p", f"wear_ledger:={out / 'wear_ledger.npz'}",
    ]  # fmt: skip
    for param in extra:
        command += ["-p", param]
    print(f"demo: ROS_DOMAIN_ID {env['ROS_DOMAIN_ID']}, node: {' '.join(command[1:])}", flush=True)
    print(f"demo: files in {out}", flush=True)
    log = open(out / "node.log", "w")  # noqa: SIM115 (closed after the node exits)
    node_process = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
    rclpy.init()
    monitor = player = None
    start = time.monotonic()
    try:
        monitor, player = (
            Monitor(worlds=len(DESIGNS) if scenario == "designs" else 1),
            Player(
                str(shipped_file(bag) if scenario in SCENARIOS else Path(bag)),
                follow_clock=True,
                wait_for_subscribers=120.0,
            ),
        )
        executor = rclpy.executors.SingleThreadedExecutor()
        executor.add_node(monitor)
        executor.add_node(player)
        wall = None
        finish = math.inf  # wall time to stop listening, once the last window is in
        while node_process.poll() is None and time.monotonic() < finish:
            executor.spin_once(timeout_sec=0.05)
            if monitor.grids and finish == math.inf:
                last = monitor.grids[-1]
                end = seconds_of(last.header.stamp)
                # The player's clock can lag the node's: let it play the whole span.
                played = player.done or player.played_for() >= duration
                if end + 0.5 * last.window_duration > duration and played:
                    wall = time.monotonic() - start
                    finish = time.monotonic() + 1.0  # its sound levels may still be in flight
        if wall is None:
            wall = time.monotonic() - start
    finally:
        if node_process.poll() is None:
            node_process.send_signal(signal.SIGINT)
            try:
                node_process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                node_process.kill()
        log.close()
        for n in (monitor, player):
            if n is not None:
                n.destroy_node()
        rclpy.try_shutdown()
    summary = summarise(monitor, wall, duration)
    summary["device"] = device
    summary["scenario"] = scenario
    if scenario == "designs":
        summary["world_scenes"] = list(DESIGNS)
    summary["plant_alarms"] = monitor.alarms
    summary["plant_levels"] = monitor.levels
    summary["inputs_played"] = player.published
    summary["node_exit_code"] = node_process.returncode
    record = out / "summary.json"  # the node's, written as it shut down
    if record.is_file():
        summary["anomaly_warnings"] = json.loads(record.read_text()).get("anomaly_warnings", [])
    summary["files"] = {
        "directory": str(out),
        **{p.name: str(p) for p in sorted(out.iterdir())},
        "demo_summary.json": str(out / "demo_summary.json"),
    }
    (out / "demo_summary.json").write_text(json.dumps(summary, indent=2))
    print(report(summary))
    print(json.dumps(summary))
    return 0 if "error" not in summary and node_process.returncode == 0 else 1
