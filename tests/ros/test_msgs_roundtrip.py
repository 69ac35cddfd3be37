"""dem_msgs messages cross a process boundary over Fast DDS and decode to what was sent.

Each test starts two separate Python processes, a publisher and a subscriber (this file run as
a script), in a ROS domain of its own with localhost-only discovery. The subscriber decodes the
message, flattens every field (nested ones as `a.b.c`, sequence items as `a.0.b`) into an .npz
file, and the test compares that with the payload it asked the publisher to send. Messages
are compared decoded, never as bytes: Fast-CDR leaves padding bytes uninitialised.

Reference: ROS 2 Jazzy rmw_fastrtps_cpp over localhost (ROS_AUTOMATIC_DISCOVERY_RANGE).
"""

import array
import itertools
import os
import subprocess
import sys
import uuid
from pathlib import Path

import numpy as np
import pytest

# How long one side waits for the other before it gives up [s].
PEER_TIMEOUT = 30.0
# How long the isolation test listens for a message that must not arrive [s].
SILENCE_WINDOW = 3.0

# Domain ids 1-100 are valid for Fast DDS on one host. Start from the pid so that two suites
# running at once on one machine (a developer's and CI's) are unlikely to share a domain;
# topic names carry a random token as well, so even a shared domain cannot mix them up.
_domain_ids = itertools.count(os.getpid() % 50)


def next_domain_id() -> int:
    """Returns a ROS domain id no other test of this run uses."""
    return 1 + next(_domain_ids) % 100


# --- Payloads: plain dicts and numpy arrays, so the test side needs neither rclpy nor dem_msgs.


def grid_payload() -> dict:
    """An impact-energy grid of a 3.2 m x 1.6 m x 2.4 m chute at 50 mm cells, mostly empty."""
    rng = np.random.default_rng(20240601)
    nx, ny, nz = 64, 32, 48
    cell_count = nx * ny * nz
    impact_count = np.zeros(cell_count, np.uint32)
    energy = np.zeros(cell_count, np.float32)
    hit = rng.choice(cell_count, size=cell_count // 20, replace=False)  # cells on the walls
    impact_count[hit] = rng.integers(1, 400, size=hit.size, dtype=np.uint32)
    energy[hit] = (rng.gamma(2.0, 0.05, size=hit.size) * impact_count[hit]).astype(np.float32)
    return {
        "header": {"stamp": {"sec": 1718000000, "nanosec": 250000000}, "frame_id": "chute"},
        "origin": {"x": -1.6, "y": -0.8, "z": 0.05},
        "cell_size": 0.05,
        "nx": nx,
        "ny": ny,
        "nz": nz,
        "window_duration": 2.0,
        "energy": energy,
        "impact_count": impact_count,
        "energy_total": float(energy.astype(np.float64).sum()),
        "impact_count_total": int(impact_count.astype(np.uint64).sum()),
        "impact_count_outside": 17,
    }


def sound_payload() -> dict:
    """Three virtual microphones, one of which heard nothing (-inf dB)."""
    levels = [
        ("walkway_north", (1.2, -2.0, 1.6), 91.25),
        ("head_pulley", (0.0, 0.4, 3.1), 97.5),
        ("tail_silent", (-6.0, 0.0, 1.0), -np.inf),
    ]
    return {
        "header": {"stamp": {"sec": 1718000002, "nanosec": 0}, "frame_id": "chute"},
        "window_duration": 1.0,
        "levels": [
            {
                "name": name,
                "position": {"x": x, "y": y, "z": z},
                "sound_pressure_level": np.float32(level),
                "a_weighted_level": np.float32(level - 2.5),
                "band_frequencies": np.array([63, 125, 250, 500, 1e3, 2e3, 4e3, 8e3], np.float32),
                "band_levels": np.float32(level) - np.arange(8, dtype=np.float32),
            }
            for name, (x, y, z), level in levels
        ],
    }


def status_payload() -> dict:
    """A live twin that falls behind the wall clock and says why."""
    return {
        "header": {"stamp": {"sec": 1718000003, "nanosec": 500}, "frame_id": ""},
        "scene": "633_head_chute",
        "mode": 0,  # MODE_LIVE
        "sim_time": 1234.5678,
        "real_time_factor": np.float32(0.62),
        "time_step": 2.5e-5,
        "steps_per_second": np.float32(24800.0),
        "particle_count": 41873,
        "particle_capacity": 200000,
        "particle_mass": 812.25,
        "belt_speed": np.float32(3.2),
        "moisture": np.float32(6.5),
        "feed_rate": np.float32(500.0),
        "input_age": np.float32(0.15),
        "level": 1,  # WARN
        "message": "real-time factor 0.62 < 0.95 (solver cannot keep up)",
        "lost_mass": 8.6927,
        "anomaly_count": 193,
        "monitor_level": 2,  # ERROR
        "monitor_message": "outflow: measured 0.0 t/h against predicted 498.2 since t=1230.0 s",
        "acoustic_gain_offset": np.float32(-1.25),
        "acoustic_gain_sigma": np.float32(0.375),
        "measured_outflow": np.float32(0.0),
        "predicted_outflow": np.float32(498.25),
    }


def life_payload() -> dict:
    """Three patches, one unlined (NaN) and one that does not wear (inf)."""
    return {
        "header": {"stamp": {"sec": 1718000004, "nanosec": 0}, "frame_id": "chute"},
        "geometry": "3f2a9c0d11e4b7a8",
        "watched_time": 2.5e6,
        "first_patch": 1,
        "first_surface": "deflector",
        "first_position": {"x": 0.5, "y": -0.25, "z": 2.0},
        "first_days_current": 412.5,
        "first_days_mean": 530.25,
        "remaining": np.array([11.5, 7.25, np.nan], np.float32),
        "days_current": np.array([np.inf, 412.5, np.nan], np.float32),
        "days_mean": np.array([np.inf, 530.25, np.nan], np.float32),
    }


PAYLOADS = {
    "ImpactEnergyGrid": grid_payload,
    "LinerLife": life_payload,
    "SoundLevels": sound_payload,
    "TwinStatus": status_payload,
}


def flatten(value, prefix: str = "") -> dict:
    """Flattens nested dicts/messages and lists into {"a.b": leaf, "a.0.b": leaf}."""
    if hasattr(value, "get_fields_and_field_types"):  # a ROS message
        value = {name: getattr(value, name) for name in value.get_fields_and_field_types()}
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = [(str(index), item) for index, item in enumerate(value)]
    else:
        leaf = np.array(value) if isinstance(value, array.array) else value
        return {prefix[:-1]: leaf}
    flat = {}
    for name, item in items:
        flat.update(flatten(item, f"{prefix}{name}."))
    return flat


# --- Peer processes (run as `python this_file.py pub|sub TYPE TOPIC [OUT]`).


def to_message(cls, spec: dict):
    """Builds a message of class cls from a payload dict (nested messages built alike)."""
    import importlib

    message = cls()
    for name, field_type in cls.get_fields_and_field_types().items():
        value = spec[name]
        if isinstance(value, dict):
            value = to_message(type(getattr(message, name)), value)
        elif isinstance(value, list):
            package, _, element = field_type.removeprefix("sequence<").rstrip(">").partition("/")
            element_cls = getattr(importlib.import_module(f"{package}.msg"), element)
            value = [to_message(element_cls, item) for item in value]
        elif isinstance(value, np.ndarray):
            # array.array is the fast path (ROS_FROM_PYPI.md): an ndarray costs ~1 ms per 10k.
            value = array.array(getattr(message, name).typecode, value.tobytes())
        elif isinstance(value, np.generic):
            value = value.item()
        setattr(message, name, value)
    return message


def message_class(type_name: str):
    """Returns the dem_msgs.msg class of that name."""
    import dem_msgs.msg

    return getattr(dem_msgs.msg, type_name)


def qos():
    """Reliable and transient-local: a subscriber that joins late still gets the sample."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(
        depth=1,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
    )


def run_publisher(type_name: str, topic: str) -> int:
    """Publishes one sample, then keeps serving it until stdin closes (the test is done)."""
    import rclpy

    rclpy.init()
    node = rclpy.create_node("roundtrip_publisher")
    try:
        publisher = node.create_publisher(message_class(type_name), topic, qos())
        publisher.publish(to_message(message_class(type_name), PAYLOADS[type_name]()))
        print("published", flush=True)
        sys.stdin.read()  # Fast DDS threads answer the late subscriber meanwhile
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def run_subscriber(type_name: str, topic: str, out: str, timeout: float) -> int:
    """Waits for one sample and writes its flattened fields to out (.npz); 1 on timeout."""
    import time

    import rclpy

    rclpy.init()
    node = rclpy.create_node("roundtrip_subscriber")
    received = []
    try:
        node.create_subscription(message_class(type_name), topic, received.append, qos())
        deadline = time.monotonic() + timeout
        while not received and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    if not received:
        print(f"no {type_name} on {topic} within {timeout} s", file=sys.stderr)
        return 1
    np.savez(out, **{key: np.asarray(value) for key, value in flatten(received[0]).items()})
    return 0


# --- Tests.


def ros_env(tmp_path: Path, domain_id: int) -> dict:
    """The environment of one peer: its own domain, localhost discovery, logs in tmp_path."""
    env = dict(os.environ)
    env.pop("ROS_LOCALHOST_ONLY", None)  # deprecated, and it overrides the discovery range
    env.update(
        ROS_DOMAIN_ID=str(domain_id),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        ROS_LOG_DIR=str(tmp_path / "ros_log"),
        RMW_IMPLEMENTATION="rmw_fastrtps_cpp",
    )
    return env


def start_peer(args: list[str], env: dict, **kwargs) -> subprocess.Popen:
    """Starts this file as a peer process with the given arguments."""
    command = [sys.executable, str(Path(__file__).resolve()), *args]
    return subprocess.Popen(command, env=env, text=True, **kwargs)


def roundtrip(
    tmp_path: Path, type_name: str, publisher_domain: int, subscriber_domain: int, timeout: float
) -> tuple[subprocess.CompletedProcess, Path]:
    """Runs a publisher and a subscriber process; returns the subscriber's result and output."""
    topic = f"roundtrip_{uuid.uuid4().hex[:12]}"
    out = tmp_path / f"{type_name}.npz"
    publisher = start_peer(
        ["pub", type_name, topic],
        ros_env(tmp_path, publisher_domain),
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    subscriber = None
    try:
        subscriber = start_peer(
            ["sub", type_name, topic, str(out), str(timeout)],
            ros_env(tmp_path, subscriber_domain),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        stdout, stderr = subscriber.communicate(timeout=timeout + PEER_TIMEOUT)
        publisher_out, publisher_err = publisher.communicate(input="", timeout=PEER_TIMEOUT)
    finally:
        for process in (subscriber, publisher):
            if process is not None:
                process.kill()  # no-op once it has exited; never leave a peer behind
    result = subprocess.CompletedProcess(subscriber.args, subscriber.returncode, stdout, stderr)
    assert publisher.returncode == 0, f"publisher failed:\n{publisher_out}\n{publisher_err}"
    return result, out


@pytest.mark.parametrize("type_name", sorted(PAYLOADS))
def test_message_roundtrip_between_processes(tmp_path: Path, type_name: str) -> None:
    """Every field of a dem_msgs message arrives in another process exactly as sent."""
    domain_id = next_domain_id()
    result, out = roundtrip(tmp_path, type_name, domain_id, domain_id, PEER_TIMEOUT)
    assert result.returncode == 0, f"subscriber failed:\n{result.stdout}\n{result.stderr}"

    expected = flatten(PAYLOADS[type_name]())
    with np.load(out) as received:
        assert sorted(received.files) == sorted(expected), "fields differ from the payload"
        for key, value in expected.items():
            value = np.asarray(value)
            if value.dtype.kind in "fu" and value.ndim == 1:  # float32[] / uint32[] keep dtype
                assert received[key].dtype == value.dtype, key
            np.testing.assert_array_equal(received[key], value, err_msg=key)


def test_domains_are_isolated(tmp_path: Path) -> None:
    """A subscriber in another ROS_DOMAIN_ID hears nothing: the per-test domains isolate."""
    publisher_domain, subscriber_domain = next_domain_id(), next_domain_id()
    result, out = roundtrip(
        tmp_path, "TwinStatus", publisher_domain, subscriber_domain, SILENCE_WINDOW
    )
    assert result.returncode == 1, f"received across domains:\n{result.stdout}{result.stderr}"
    assert not out.exists()


if __name__ == "__main__":
    role, type_name, topic, *rest = sys.argv[1:]
    if role == "pub":
        sys.exit(run_publisher(type_name, topic))
    sys.exit(run_subscriber(type_name, topic, rest[0], float(rest[1])))
