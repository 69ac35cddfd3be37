"""The node with worlds: the demo chute as built and two other designs of it run as worlds of
one solver under the same plant inputs. Each world publishes its own window outputs under
~/world_<k>/, on one clock with world 0's, and the worlds' mean and spread under ~/ensemble/
are the mean and the sample standard deviation of what the worlds themselves published."""

import copy
import signal
from pathlib import Path

import numpy as np
import yaml

from dem_msgs.msg import ImpactEnergyGrid, SoundLevels

from .test_msgs_roundtrip import next_domain_id
from .test_node import Probe, output_until, start_node

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "config" / "scenes" / "demo_transfer.yaml"
TOPICS = {
    "world_0": "/dem_twin/{}",
    "world_1": "/dem_twin/world_1/{}",
    "world_2": "/dem_twin/world_2/{}",
    "mean": "/dem_twin/ensemble/mean/{}",
    "spread": "/dem_twin/ensemble/spread/{}",
}


def _designs(folder: Path) -> list[Path]:
    """Two other designs of the demo chute: its receiving belt lower, and its feed belt of a
    rubber with less friction (which the feed strikes first)."""
    base = yaml.safe_load(DEMO.read_text())
    for mesh in base["meshes"]:
        mesh["file"] = str((DEMO.parent / mesh["file"]).resolve())
    lower, smooth = copy.deepcopy(base), copy.deepcopy(base)
    lower["name"], smooth["name"] = "demo_lower_belt", "demo_smooth_belt"
    belt = next(b for b in lower["belts"] if b["name"] == "receiving_belt")
    belt["centre"] = [belt["centre"][0], belt["centre"][1], belt["centre"][2] - 0.15]
    smooth["interactions"][1]["friction"] = 0.5  # lime on rubber
    paths = []
    for scene in (lower, smooth):
        paths.append(folder / f"{scene['name']}.yaml")
        paths[-1].write_text(yaml.safe_dump(scene))
    return paths


def test_worlds_publish_their_own_outputs_and_their_statistics(tmp_path):
    domain = next_domain_id()
    others = ",".join(f"'{p}'" for p in _designs(tmp_path))
    process = start_node(
        domain, tmp_path, "realtime:=false", "window:=0.05", f"worlds:=[{others}]"
    )
    probe = Probe(domain)
    got = {(who, kind): {} for who in TOPICS for kind in ("grid", "sound")}
    kinds = {"grid": (ImpactEnergyGrid, "impact_energy"), "sound": (SoundLevels, "sound_levels")}
    for (who, kind), by_stamp in got.items():
        msg_type, topic = kinds[kind]
        probe.node.create_subscription(
            msg_type,
            TOPICS[who].format(topic),
            lambda m, d=by_stamp: d.setdefault((m.header.stamp.sec, m.header.stamp.nanosec), m),
            100,
        )

    def complete() -> list:
        stamps = set.intersection(*(set(d) for d in got.values()))
        return sorted(s for s in stamps if got["world_0", "grid"][s].energy_total > 0)

    try:
        probe.spin_until(lambda: len(complete()) >= 3, timeout=240)
    finally:
        probe.close()
        process.send_signal(signal.SIGINT)
        out, _ = process.communicate(timeout=60)
    assert "worlds beside demo_transfer: demo_lower_belt, demo_smooth_belt" in out
    differ = 0
    for stamp in complete():
        grids = [got[f"world_{k}", "grid"][stamp] for k in range(3)]
        energy = np.array([np.asarray(g.energy, np.float64) for g in grids])
        mean, spread = got["mean", "grid"][stamp], got["spread", "grid"][stamp]
        assert np.allclose(mean.energy, energy.mean(axis=0), rtol=1e-5, atol=1e-9)
        assert np.allclose(spread.energy, energy.std(axis=0, ddof=1), rtol=1e-5, atol=1e-9)
        totals = energy.sum(axis=1)
        assert np.isclose(spread.energy_total, totals.std(ddof=1), rtol=1e-5)
        assert mean.window_duration == grids[0].window_duration
        levels = [got[f"world_{k}", "sound"][stamp].levels for k in range(3)]
        for m, mic in enumerate(got["mean", "sound"][stamp].levels):
            spl = [lv[m].a_weighted_level for lv in levels]
            assert mic.name == levels[0][m].name
            assert np.isclose(mic.a_weighted_level, np.mean(spl), rtol=1e-5)
            s = got["spread", "sound"][stamp].levels[m]
            # float32 levels: their rounding (4e-6 dB at 40 dB) bounds the spread's agreement
            assert np.isclose(s.a_weighted_level, np.std(spl, ddof=1), rtol=1e-4, atol=2e-5)
        differ += int(not np.array_equal(energy[0], energy[2]))
    assert differ > 0  # the designs' grids are not one grid thrice


def test_worlds_with_checkpoints_fail_configure_saying_so(tmp_path):
    """A batch of worlds is not checkpointed: asked for both, configure fails with the reason
    (and the node does not crash)."""
    domain = next_domain_id()
    other = _designs(tmp_path)[0]
    process = start_node(
        domain, tmp_path, "realtime:=false", f"worlds:=['{other}']",
        f"checkpoint_path:={tmp_path / 'run.ckpt'}",
    )  # fmt: skip
    output = output_until(process, "configure failed")
    assert "configure failed: worlds: a batch of worlds is not checkpointed" in output
    assert "Traceback" not in output


def test_an_ensemble_file_runs_its_members_as_worlds(tmp_path):
    """``ensemble``: the members drawn around the scene run as worlds 1, 2 and publish there."""
    spec = tmp_path / "ensemble.yaml"
    spec.write_text("members: 2\nperturb: {moisture: 1.0, material: {friction: 0.1}}\n")
    domain = next_domain_id()
    process = start_node(domain, tmp_path, "realtime:=false", "window:=0.05",
                         f"ensemble:={spec}")  # fmt: skip
    probe = Probe(domain)
    got = {k: [] for k in (1, 2)}
    for k, seen in got.items():
        topic = f"/dem_twin/world_{k}/impact_energy"
        probe.node.create_subscription(ImpactEnergyGrid, topic, seen.append, 100)
    try:
        probe.spin_until(lambda: all(len(v) >= 2 for v in got.values()), timeout=240)
    finally:
        probe.close()
        process.send_signal(signal.SIGINT)
        out, _ = process.communicate(timeout=60)
    members = "demo_transfer_member-00, demo_transfer_member-01"
    assert f"worlds beside demo_transfer: {members}" in out
