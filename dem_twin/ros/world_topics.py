"""The node's outputs for the other worlds of a live batch (``worlds`` parameter): each world's
window outputs under ``~/world_<k>/`` (the topics world 0 has under ``~/``), and the worlds'
statistics of each window, their mean under ``~/ensemble/mean/`` and their spread (sample
standard deviation) under ``~/ensemble/spread/``: the impact grid where the worlds share one
(``impact_energy``) and the levels of the microphones they share (``sound_levels``). Packing
only: the numbers come from the twins (``ensemble.window_statistics``)."""

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile

from ..ensemble import window_statistics
from ..sinks import window_messages
from . import messages

STATISTICS = ("mean", "spread")


class WorldTopics:
    """Publishers of worlds 1, 2, ... of ``live``'s batch, and of the worlds' statistics.

    Args:
        node: the lifecycle node that owns the publishers.
        live: the live loop of world 0 (its ``others`` are the batch's other worlds).
        meta: world 0's ``sink_meta()`` (the statistics take its grid and microphones).
        record: called with (topic, message, stamp [s]) for each message published (the
            node's recording), or None.
    """

    def __init__(self, node, live, meta: dict, record=None):
        latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node, self.record = node, record
        self.worlds = []
        for twin in live.others:
            world_meta = twin.sink_meta()
            publishers = {
                key: node.create_lifecycle_publisher(
                    kind, f"~/world_{twin.world}/{messages.TOPICS[key]}", latched
                )
                for key, kind in messages.CLASSES.items()
            }
            mics = {m.name: m.position for m in twin.scene.microphones}
            centres = window_messages.cell_centres(world_meta)
            self.worlds.append((world_meta, centres, mics, publishers))
        self.meta = meta
        self.mics = {m.name: m.position for m in live.twin.scene.microphones}
        self.statistics = {
            (stat, key): node.create_lifecycle_publisher(
                messages.CLASSES[key], f"~/ensemble/{stat}/{messages.TOPICS[key]}", latched
            )
            for stat in STATISTICS
            for key in ("grid", "sound")
        }

    def publish(self, window, seconds: float, frame_id: str) -> None:
        """The other worlds' outputs of ``window`` (a ``live.Window``) and the statistics of
        every world's, stamped ``seconds``."""
        duration = window.end - window.start
        for frame, (meta, centres, mics, publishers) in zip(
            window.others, self.worlds, strict=True
        ):
            for key, msg in messages.window(
                frame, meta, centres, mics, duration, seconds, frame_id
            ):
                self._send(publishers[key], msg, seconds)
        frames = [window.frame, *window.others]
        stats = window_statistics(frames)
        sensed = [f["sensors"]["window"] for f in frames if "sensors" in f]
        totals = [
            [w["impact_energy"].astype(np.float64).sum() for w in sensed],
            [w["impact_count"].sum() for w in sensed],
        ]
        for stat in STATISTICS:
            frame = stats[stat]
            if "sensors" in frame:
                grid = window_messages.impact_grid(frame, self.meta, seconds, frame_id)
                if stat == "spread":  # the spread of the worlds' totals, not a sum of spreads
                    energy, count = (np.std(t, ddof=1) if len(t) > 1 else 0.0 for t in totals)
                    grid["energy_total"], grid["impact_count_total"] = float(energy), round(count)
                msg = messages.to_message(messages.CLASSES["grid"], grid)
                self._send(self.statistics[stat, "grid"], msg, seconds)
            mics = {n: p for n, p in self.mics.items() if n in frame.get("sound_levels", {})}
            if mics:
                levels = window_messages.sound_levels(
                    frame, mics, duration, seconds, frame_id, self.meta["sound_band_hz"]
                )
                msg = messages.to_message(messages.CLASSES["sound"], levels)
                self._send(self.statistics[stat, "sound"], msg, seconds)

    def publishers(self) -> list:
        """Every publisher this made (the node destroys them at cleanup)."""
        own = [p for *_, publishers in self.worlds for p in publishers.values()]
        return own + list(self.statistics.values())

    def _send(self, publisher, msg, seconds: float) -> None:
        publisher.publish(msg)
        if self.record is not None:
            self.record(publisher.topic_name, msg, seconds)
