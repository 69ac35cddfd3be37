"""The node writes checkpoints while it runs and starts from one: a node killed with SIGKILL
is continued by a new node from its last checkpoint, at the simulated time that checkpoint
holds; a file that is not a checkpoint of the scene fails the configure step, named."""

import signal
import time
from pathlib import Path

import dem_twin
from dem_msgs.msg import TwinStatus

from .test_msgs_roundtrip import next_domain_id
from .test_node import TIMEOUT, Probe, output_until, start_node

DEMO = Path(dem_twin.__file__).parent.parent / "config" / "scenes" / "demo_transfer.yaml"


def _wait_for_file(path: Path, probe: Probe) -> None:
    end = time.monotonic() + TIMEOUT
    while not path.is_file():
        assert time.monotonic() < end, f"no checkpoint at {path}"
        probe.spin_for(0.2)


def test_a_killed_node_is_continued_from_its_checkpoint(tmp_path):
    checkpoint = tmp_path / "demo.ckpt"
    domain = next_domain_id()
    first = start_node(
        domain, tmp_path, "realtime:=false", "window:=0.02", "publish_rate:=5.0",
        f"checkpoint_path:={checkpoint}", "checkpoint_period:=1.0",
    )  # fmt: skip
    probe = Probe(domain)
    try:
        _wait_for_file(checkpoint, probe)
        probe.spin_for(1.5)  # at least one more, written over the first
    finally:
        first.send_signal(signal.SIGKILL)  # a crash: no shutdown, no last checkpoint
        first.communicate(timeout=30)
        probe.close()
    saved = dem_twin.Twin(DEMO, checkpoint=checkpoint)  # whole and loadable after the kill
    assert saved.time > 0.0 and saved.diagnostics()["particle_count"] > 0

    domain = next_domain_id()
    second = start_node(
        domain, tmp_path, "realtime:=false", "window:=0.02", "publish_rate:=5.0",
        f"checkpoint:={checkpoint}",
    )  # fmt: skip
    probe = Probe(domain)
    try:
        probe.spin_until(lambda: len(probe.got["status"]) >= 1)
        status: TwinStatus = probe.got["status"][0]
        # The new node continues at the checkpoint's time: its first status is past it, by
        # the few windows it ran before publishing, not back at the scene's start.
        assert saved.time <= status.sim_time < saved.time + 2.0
        assert status.particle_count > 0
    finally:
        probe.close()
        second.send_signal(signal.SIGINT)
        output, _ = second.communicate(timeout=60)
    assert second.returncode == 0, output
    assert f"continuing from checkpoint {checkpoint}" in output


def test_a_file_that_is_not_a_checkpoint_fails_configure_naming_it(tmp_path):
    junk = tmp_path / "junk.ckpt"
    junk.write_bytes(b"\x00" * 64)
    domain = next_domain_id()
    process = start_node(domain, tmp_path, "realtime:=false", f"checkpoint:={junk}")
    output = output_until(process, "configure failed")
    assert f"configure failed: {junk}: not a dem_twin checkpoint" in output
    assert "Traceback" not in output
