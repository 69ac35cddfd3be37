"""The node beside the plant's own sensors: measured sound and outflow subscribed and compared
with the twin's windows, the acoustic gain tracked online, hold-up alarms from the twin's own
state, and the wear ledger with the liners' remaining life.

The judging is ``dem_twin.monitor`` and ``dem_twin.liner`` (no ROS); here are the
subscriptions, the parameters and the messages. No physics.
"""

import math

import numpy as np
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float32

from dem_msgs.msg import LinerLife

from ..liner import WearLedger
from ..monitor import GainTracker, MassBalance, Residual, worst
from . import messages

SOUND_RANGE = (0.0, 200.0)
"""Measured levels accepted [dB]."""
OUTFLOW_RANGE = (0.0, 1e5)
"""Measured mass flows accepted [t/h]."""


class PlantWatch:
    """What the node does with the plant's sensors and the wear ledger; built at configure.

    Args:
        node: the ``TwinNode`` (its parameters, logger, subscriptions and publishers).
        twin: the node's ``LiveTwin``.
        meta: ``Twin.sink_meta()``.
    """

    def __init__(self, node, live, meta):
        self.node, self.live = node, live
        p = node.p
        scene = live.twin.scene
        self.weighting = p("measured_sound_weighting")
        self._key = "sound_levels_a" if self.weighting == "A" else "sound_levels"
        unit = "dB(A)" if self.weighting == "A" else "dB"
        hold, stale = p("monitor_hold"), p("input_timeout")
        self.warmup = p("monitor_warmup")
        self.sound: dict[str, Residual] = {}
        self.gain = None
        self._received: dict[str, list] = {}
        self.subscriptions = []
        self.rejected = 0
        pattern = p("measured_sound_topic")
        if pattern and scene.microphones:
            self.gain = GainTracker(
                p("gain_drift"), p("gain_noise"), p("gain_bound"), p("gain_gate"), hold
            )
            for mic in scene.microphones:
                name = f"sound {mic.name}"
                self.sound[mic.name] = Residual(
                    name, unit, p("sound_warn"), p("sound_error"), hold, stale=stale
                )
                self._subscribe(pattern.replace("{mic}", mic.name), name, SOUND_RANGE)
        self.outflow = None
        self.outlets = [o for o in p("outflow_outlets") if o] or [o[0] for o in scene.outlets]
        unknown = set(self.outlets) - {o[0] for o in scene.outlets}
        if unknown:
            raise ValueError(f"outflow_outlets: no outlet {sorted(unknown)} in the scene")
        if p("measured_outflow_topic"):
            # thresholds in t/h, set each window from the feed in force
            self.outflow = Residual("outflow", "t/h", 1.0, 1.0, hold, stale=stale)
            self._subscribe(p("measured_outflow_topic"), "outflow", OUTFLOW_RANGE)
        self.balance = MassBalance(
            p("holdup_span"), p("holdup_warmup"), p("holdup_rise"), p("region_rise"),
            p("outflow_balance_warn"), p("outflow_balance_error"), hold,
        )  # fmt: skip
        self._out_mass = None
        self._levels: dict[str, str] = {}  # each verdict's level at the last window
        self.life = None
        """The liners' remaining life after the last window (``WearLedger.life``)."""
        self.predicted_outflow = math.nan
        self.measured_outflow = math.nan
        self.ledger, self.ledger_path = None, p("wear_ledger")
        self._add_wear = p("wear_ledger_add")
        patches = meta["patches"]
        if self.ledger_path and len(patches["area"]):
            self.ledger = WearLedger(patches, p("liner_rate_window"))
            node.get_logger().info(self.ledger.load(self.ledger_path))
            self._walls = [w.name for w in scene.walls]
            self._patches = patches

    def _subscribe(self, topic: str, name: str, bounds) -> None:
        self._received[name] = []

        def take(msg, name=name):
            value = float(msg.data)
            if not (math.isfinite(value) and bounds[0] <= value <= bounds[1]):
                self.rejected += 1
                self.node.get_logger().warning(
                    f"measured {name} {value} rejected (accepted {bounds[0]:g}-{bounds[1]:g})",
                    throttle_duration_sec=5.0,
                )
                return
            self._received[name].append(value)
            target = self.outflow if name == "outflow" else self.sound[name[len("sound ") :]]
            target.measured(self.live.twin.time, value)

        self.subscriptions.append(
            self.node.create_subscription(Float32, topic, take, qos_profile_sensor_data)
        )

    # ------------------------------------------------------------------ windows
    def window(self, w) -> list[tuple[str, str, str]]:
        """Judge one accumulation window (``live.Window``); returns the alarms raised or
        cleared by it (name, level, message)."""
        frame, span = w.frame, w.end - w.start
        d = frame["diagnostics"]
        out_mass = sum(d["outlet_mass"][o] for o in self.outlets)
        if self._out_mass is not None:
            self.predicted_outflow = (out_mass - self._out_mass) / span * 3.6
        self._out_mass = out_mass
        feed = self.live.inputs["feed_rate"].value  # t/h
        judged = w.end >= self.warmup
        if self.sound and self._key in frame and judged:
            self._judge_sound(w, frame[self._key])
        if self.outflow is not None and judged and math.isfinite(self.predicted_outflow):
            values = self._received["outflow"]
            self.outflow.warn = max(self.node.p("outflow_warn") * feed, 1e-3)
            self.outflow.error = max(self.node.p("outflow_error") * feed, self.outflow.warn)
            self.outflow.window(w.start, w.end, values, self.predicted_outflow)
            self.measured_outflow = self.outflow.verdict.values.get("measured", math.nan)
        for values in self._received.values():
            values.clear()
        fed = d["inserted_mass"]
        self.balance.window(
            w.end, fed, out_mass, d["particle_mass"], feed / 3.6, frame.get("regions", {})
        )
        if self.ledger is not None:
            if self._add_wear and "patches" in frame:
                self.ledger.add(frame["patches"]["wear_rate_window"], span)
            self.life = self.ledger.life()
        changes = []
        for v in self.verdicts():
            if self._levels.get(v.name, "OK") != v.level:
                changes.append((v.name, v.level, v.message))
            self._levels[v.name] = v.level
        return changes

    def _judge_sound(self, w, predicted: dict) -> None:
        """Each microphone's measured level against its prediction with the tracked gain;
        the gain is updated first from every microphone's window (measured - predicted)."""
        means = {}
        for mic in self.sound:
            values = self._received[f"sound {mic}"]
            if values:
                means[mic] = float(10.0 * np.log10(np.mean(10.0 ** (np.array(values) / 10.0))))
        for mic, level in means.items():
            self.gain.update(w.end, level - predicted[mic])
        for mic, residual in self.sound.items():
            values = [means[mic]] if mic in means else []
            residual.window(w.start, w.end, values, predicted[mic] + self.gain.x)

    # ------------------------------------------------------------------ reporting
    def verdicts(self) -> list:
        out = [r.verdict for r in self.sound.values()]
        out += [self.gain.verdict] if self.gain is not None else []
        out += [self.outflow.verdict] if self.outflow is not None else []
        return out + list(self.balance.verdicts)

    def entries(self) -> list[tuple]:
        """/diagnostics entries: one per comparison and alarm."""
        entries = [
            (f"dem_twin: plant {v.name}", v.level, v.message, v.values) for v in self.verdicts()
        ]
        if self.life is not None:
            life = self.life
            first = life["first"]
            where = self._walls[self._patches["wall"][first]] if first >= 0 else "none"
            values = {
                "path": self.ledger_path,
                "geometry": self.ledger.fingerprint,
                "watched_days": self.ledger.watched_s / 86400.0,
                "first_patch": first,
                "first_surface": where,
            }
            if first >= 0:
                values["days_current"] = float(life["days_current"][first])
                values["days_mean"] = float(life["days_mean"][first])
            entries.append(
                ("dem_twin: liner life", "OK", f"first to wear through: {where}", values)
            )
        return entries

    def status_fields(self) -> dict:
        """TwinStatus's monitoring fields."""
        top = worst(self.verdicts())
        return {
            "monitor_level": messages.LEVELS[top.level] if top else 0,
            "monitor_message": top.message if top and top.level != "OK" else "ok",
            "acoustic_gain_offset": self.gain.x if self.gain else 0.0,
            "acoustic_gain_sigma": self.gain.sigma if self.gain else math.nan,
            "measured_outflow": self.measured_outflow,
            "predicted_outflow": self.predicted_outflow,
        }

    def life_message(self, seconds: float, frame_id: str) -> LinerLife | None:
        """The liners' remaining life (None without a ledger)."""
        if self.life is None:
            return None
        life = self.life
        first = life["first"]
        msg = LinerLife(
            header=messages.header(seconds, frame_id),
            geometry=self.ledger.fingerprint,
            watched_time=self.ledger.watched_s,
            first_patch=first,
            first_surface=self._walls[self._patches["wall"][first]] if first >= 0 else "",
        )
        if first >= 0:
            x, y, z = (float(c) for c in self._patches["centre"][first])
            msg.first_position.x, msg.first_position.y, msg.first_position.z = x, y, z
            msg.first_days_current = float(life["days_current"][first])
            msg.first_days_mean = float(life["days_mean"][first])
        else:
            msg.first_days_current = msg.first_days_mean = math.inf
        for key, name in (("remaining_mm", "remaining"), ("days_current", "days_current"),
                          ("days_mean", "days_mean")):  # fmt: skip
            setattr(msg, name, messages.float_array(life[key]))
        return msg

    def save(self) -> None:
        """The wear ledger to its file (a failure is logged; the run goes on)."""
        if self.ledger is None or not self._add_wear:
            return
        try:
            self.ledger.save(self.ledger_path)
        except OSError as exc:
            self.node.get_logger().error(f"wear ledger not written to {self.ledger_path}: {exc}")
