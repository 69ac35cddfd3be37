"""The node's parameters: one table of names, types, defaults, ranges and meanings, declared
with descriptors (so ``ros2 param describe`` and on-set checks see the same ranges) and
validated whenever they change. config/dem_twin.params.yaml lists the same defaults."""

import math
import re

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)

from ..live import INPUT_RANGES

D, N, B, S, DA, SA = (
    ParameterType.PARAMETER_DOUBLE,
    ParameterType.PARAMETER_INTEGER,
    ParameterType.PARAMETER_BOOL,
    ParameterType.PARAMETER_STRING,
    ParameterType.PARAMETER_DOUBLE_ARRAY,
    ParameterType.PARAMETER_STRING_ARRAY,
)


def _range(name: str) -> list[float]:
    """The live loop's default [low, high] of an input (``dem_twin.live.INPUT_RANGES``)."""
    return list(INPUT_RANGES[name][1:])


# name: (type, default, (low, high) or None, description); N: integer, D: double
PARAMETERS = {
    "scene": (S, "demo_transfer.yaml", None, "scene YAML: a path, or a file in config/scenes"),
    "device": (S, "cpu", None, "cpu, cuda or cuda:N (at configure)"),
    "realtime": (
        B,
        True,
        None,
        "pace simulated time to the wall clock; false: as fast as possible, publishing /clock",
    ),
    "window": (
        D,
        1.0,
        (0.01, 600.0),
        "accumulation window of grids and sound levels [s of simulated time] (at configure)",
    ),
    "publish_rate": (
        D,
        1.0,
        (0.1, 50.0),
        "status and /diagnostics rate [Hz, wall clock] (at activate)",
    ),
    "particles_rate": (
        D,
        0.0,
        (0.0, 10.0),
        "particles as PointCloud2 on ~/particles [Hz]; 0: off (at activate)",
    ),
    "frame_id": (S, "chute", None, "frame of the scene's coordinates in every output"),
    "belt": (
        S,
        "",
        None,
        "belt the belt_speed input drives; empty: the belt the first feeder loads (at configure)",
    ),
    "input_timeout": (
        D,
        5.0,
        (0.1, 3600.0),
        "an input silent this long [s, wall clock] is reported stale",
    ),
    "record_dir": (
        S,
        "",
        None,
        "write the run's files here when it ends (grid and wear npz, levels and flows csv, "
        "heat maps, summary.json); empty: off (at configure)",
    ),
    "record": (B, False, None, "record inputs and outputs to an MCAP file (at configure)"),
    "record_path": (
        S,
        "",
        None,
        "the MCAP file; empty: bags/dem_twin_<UTC time>.mcap under the working directory",
    ),
    "worlds": (
        SA,
        [""],
        None,
        "other scenes (paths, or files in config/scenes) run beside scene as worlds of one "
        "solver under the same plant inputs, their outputs under ~/world_<k>/ and the worlds' "
        "mean and spread under ~/ensemble/; empty: scene alone (at configure)",
    ),
    "ensemble": (
        S,
        "",
        None,
        "an ensemble file (members, seed, perturb: a sweep's ensemble section) whose members, "
        "drawn around scene, run beside it as worlds, each plant input with the member's "
        "offset; empty: none (at configure)",
    ),
    "checkpoint": (
        S,
        "",
        None,
        "continue from this checkpoint file of the scene (Twin.save_checkpoint); empty: from "
        "the scene's start (at configure)",
    ),
    "checkpoint_path": (
        S,
        "",
        None,
        "write a checkpoint of the run here every checkpoint_period and at shutdown (replaced "
        "whole each time); empty: off (at configure)",
    ),
    "checkpoint_period": (
        D,
        60.0,
        (1.0, 86400.0),
        "seconds of wall clock between checkpoints (at activate)",
    ),
    "view_port": (
        N,
        0,
        (0, 65535),
        "serve the rerun viewer stream on this port (rerun rerun+http://HOST:PORT/proxy); "
        "0: off (at configure)",
    ),
    "view_bind": (S, "127.0.0.1", None, "address the rerun server listens on (at configure)"),
    "view_rrd": (
        S,
        "",
        None,
        "also save the rerun stream to this .rrd file; empty: off (at configure)",
    ),
    "view_max_particles": (
        N,
        100000,
        (0, 10000000),
        "most particles sent to rerun per window (a subsample beyond; 0: none)",
    ),
    "autostart": (
        B,
        True,
        None,
        "configure and activate on start (else wait for lifecycle transitions)",
    ),
    "belt_speed_topic": (
        S,
        "belt_speed",
        None,
        "std_msgs/Float32 belt speed [m/s] (at configure)",
    ),
    "moisture_topic": (S, "moisture", None, "std_msgs/Float32 moisture [wt %] (at configure)"),
    "feed_rate_topic": (S, "feed_rate", None, "std_msgs/Float32 feed rate [t/h] (at configure)"),
    "belt_speed_range": (
        DA,
        _range("belt_speed"),
        None,
        "accepted belt speeds [m/s]: [low, high]",
    ),
    "moisture_range": (
        DA,
        _range("moisture"),
        None,
        "accepted moisture [wt %]: [low, high] (the scene's liquid.max_moisture also bounds it)",
    ),
    "feed_rate_range": (DA, _range("feed_rate"), None, "accepted feed rates [t/h]: [low, high]"),
    # Beside the plant's sensors (dem_twin.ros.watch; times in simulated s, the plant's in a
    # live run)
    "measured_sound_topic": (
        S,
        "",
        None,
        "std_msgs/Float32 measured level [dB] per microphone: a topic with {mic} for the "
        "microphone's name (/plant/sound/{mic}); empty: off (at configure)",
    ),
    "measured_sound_weighting": (
        S,
        "A",
        None,
        "A: the measured levels are dB(A); Z: unweighted dB (at configure)",
    ),
    "measured_outflow_topic": (
        S,
        "",
        None,
        "std_msgs/Float32 measured mass flow out of the chute [t/h] (a belt scale on the "
        "receiving belt); empty: off (at configure)",
    ),
    "outflow_outlets": (
        SA,
        [""],
        None,
        "the outlets whose flow the belt scale weighs; empty: all (at configure)",
    ),
    "monitor_warmup": (
        D,
        3.0,
        (0.0, 3600.0),
        "simulated seconds from the start before anything is judged (the chute filling)",
    ),
    "monitor_hold": (
        D,
        2.0,
        (0.0, 600.0),
        "seconds a disagreement must last before its alarm is raised, and be gone before it "
        "clears",
    ),
    "sound_warn": (D, 3.0, (0.1, 60.0), "|measured - predicted| level for WARN [dB]"),
    "sound_error": (D, 6.0, (0.1, 60.0), "|measured - predicted| level for ERROR [dB]"),
    "outflow_warn": (
        D,
        0.25,
        (0.01, 10.0),
        "|measured - predicted| outflow for WARN, as a share of the feed rate",
    ),
    "outflow_error": (
        D,
        0.5,
        (0.01, 10.0),
        "|measured - predicted| outflow for ERROR, as a share of the feed rate",
    ),
    "gain_drift": (
        D,
        1.0,
        (0.0, 100.0),
        "online acoustic calibration: random-walk drift of the gain [dB per sqrt(hour)]",
    ),
    "gain_noise": (D, 1.5, (0.01, 60.0), "one window's measured-level error [dB]"),
    "gain_bound": (D, 6.0, (0.0, 60.0), "largest offset from the scene's sound_gain_db [dB]"),
    "gain_gate": (
        D,
        3.0,
        (1.0, 100.0),
        "a measured level beyond this many standard deviations is not absorbed: an alarm",
    ),
    "holdup_warmup": (
        D,
        5.0,
        (0.0, 3600.0),
        "simulated seconds from the start whose windows the hold-up alarms never judge (the "
        "chute filling to its steady hold-up)",
    ),
    "holdup_span": (D, 5.0, (0.5, 3600.0), "seconds of windows the hold-up alarms look at"),
    "holdup_rise": (
        D,
        0.15,
        (0.0, 10.0),
        "held mass growing faster than this share of a steady feed: WARN",
    ),
    "region_rise": (
        D,
        0.1,
        (0.0, 10.0),
        "a watched region (scene key regions) filling faster than this share of the feed: WARN",
    ),
    "outflow_balance_warn": (
        D,
        0.7,
        (0.0, 1.0),
        "the twin's outflow below this share of its inflow: WARN",
    ),
    "outflow_balance_error": (
        D,
        0.3,
        (0.0, 1.0),
        "the twin's outflow below this share of its inflow: ERROR",
    ),
    "wear_ledger": (
        S,
        "",
        None,
        "wear accumulated across runs: loaded at configure, saved every wear_ledger_period "
        "and at shutdown (a changed geometry starts anew); empty: off (at configure)",
    ),
    "wear_ledger_add": (
        B,
        True,
        None,
        "add this run's wear to the ledger; false (a replay of a recorded bag): read only",
    ),
    "wear_ledger_period": (
        D,
        10.0,
        (1.0, 86400.0),
        "seconds of wall clock between saves of the wear ledger (at activate)",
    ),
    "liner_rate_window": (
        D,
        60.0,
        (0.1, 86400.0),
        "simulated seconds of windows the current wear rate is taken over (at configure)",
    ),
}

_DEVICE = re.compile(r"^(cpu|cuda(:\d+)?)$")
_TOPIC = re.compile(r"^[~/]?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")


def declare(node) -> None:
    """Declare every parameter on ``node`` with its descriptor (range included)."""
    for name, (kind, default, bounds, text) in PARAMETERS.items():
        descriptor = ParameterDescriptor(name=name, type=kind, description=text)
        if bounds is not None and kind == N:
            descriptor.integer_range = [
                IntegerRange(from_value=bounds[0], to_value=bounds[1], step=1)
            ]
        elif bounds is not None:
            descriptor.floating_point_range = [
                FloatingPointRange(from_value=bounds[0], to_value=bounds[1], step=0.0)
            ]
        node.declare_parameter(name, default, descriptor)
    reason = validate({name: node.get_parameter(name).value for name in PARAMETERS})
    if reason:
        raise ValueError(reason)


def validate(values: dict) -> str:
    """Why these parameter values are unacceptable, or "" (types and declared ranges are
    checked by rclpy itself)."""
    for name, value in values.items():
        if name == "device" and not _DEVICE.match(value):
            return f"device must be cpu, cuda or cuda:N, got {value!r}"
        if (
            name.endswith("_topic")
            and not name.startswith("measured_")
            and not _TOPIC.match(value)
        ):
            return f"{name}: {value!r} is not a valid topic name"
        if name == "view_bind" and not re.match(r"^[0-9.]+$|^[0-9a-fA-F:]+$|^localhost$", value):
            return f"view_bind must be an IP address, got {value!r}"
        if name == "measured_sound_topic" and value:
            if not _TOPIC.match(value.replace("{mic}", "mic")):
                return f"{name}: {value!r} is not a valid topic name (with {{mic}})"
        if name == "measured_outflow_topic" and value and not _TOPIC.match(value):
            return f"{name}: {value!r} is not a valid topic name"
        if name == "measured_sound_weighting" and value not in ("A", "Z"):
            return f"{name} must be A or Z, got {value!r}"
        if name == "scene" and not value.strip():
            return "scene must name a scene file"
        if name.endswith("_range"):
            if len(value) != 2 or not all(math.isfinite(v) for v in value):
                return f"{name} must be two finite numbers [low, high], got {list(value)}"
            if value[0] > value[1]:
                return f"{name}: low {value[0]} > high {value[1]}"
    return ""
