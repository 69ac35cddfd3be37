"""The live loop: plant inputs checked and applied to a twin, and simulated time paced to the
wall clock (or run as fast as possible), cut into accumulation windows.

No ROS here: the node (``dem_twin.ros.node``) feeds messages in and publishes what comes out,
and ``dem-twin bench`` can time the same loop without a middleware. The twin may be world 0 of
a batch (``worlds.Worlds``): the other worlds then run under the same plant inputs, and each
window carries their frames too.
"""

import math
import time
from dataclasses import dataclass, field

from .scene.scene import TONNES_PER_HOUR
from .twin import Twin

TICK_PERIOD = 0.02
"""Wall-clock period [s] of the real-time loop's ticks (the node's timer)."""

INPUT_RANGES: dict[str, tuple[str, float, float]] = {
    "belt_speed": ("m/s", 0.0, 10.0),
    "moisture": ("wt %", 0.0, 15.0),
    "feed_rate": ("t/h", 0.0, 5000.0),
}
"""The plant inputs: unit and the values accepted by default, [low, high] in that unit. The
node's ``<input>_range`` parameters default to these; moisture is also bounded by the scene's
``liquid.max_moisture``."""
INPUTS = tuple(INPUT_RANGES)


@dataclass
class InputChannel:
    """One plant input: values outside [low, high] or not finite are rejected and counted;
    the last good value stays in force."""

    name: str
    unit: str
    low: float
    high: float
    value: float
    """The value in force (the scene's until a good one arrives)."""
    accepted: int = 0
    rejected: int = 0
    last_reason: str = ""
    """Why the latest rejection happened (empty when none)."""
    received_at: float = -math.inf
    """Wall time [s, monotonic] of the last value received, good or not."""

    def check(self, value: float) -> str:
        """Returns why ``value`` is unacceptable, or "" when it is fine."""
        if not math.isfinite(value):
            return f"{self.name} {value} is not finite"
        if not self.low <= value <= self.high:
            return f"{self.name} {value:g} {self.unit} outside [{self.low:g}, {self.high:g}]"
        return ""

    def reject(self, reason: str) -> None:
        self.rejected += 1
        self.last_reason = reason

    def age(self, now: float) -> float:
        """Wall-clock seconds since the last value arrived (inf before the first)."""
        return now - self.received_at

    def stale(self, now: float, timeout: float) -> bool:
        """Received before, but not for ``timeout`` wall seconds."""
        return self.received_at > -math.inf and self.age(now) > timeout


@dataclass
class Window:
    """Outputs of one accumulation window: a ``Twin.frame()`` and its span [s], and the other
    worlds' frames where the twin is world 0 of a batch."""

    frame: dict
    start: float
    end: float
    others: list = field(default_factory=list)
    """The frames of worlds 1, 2, ... of the batch (none for a twin alone)."""


@dataclass
class Rates:
    """Progress over one status interval."""

    real_time_factor: float
    """Simulated seconds per wall-clock second [1]."""
    steps_per_second: float
    """Solver steps per wall-clock second [1/s]."""
    lag_dropped: float
    """Simulated time the live loop gave up catching up on since it started [s]."""


@dataclass
class LiveTwin:
    """A twin driven by plant inputs and advanced tick by tick.

    In real-time mode each ``advance`` catches simulated time up with the wall clock, doing at
    most ``max_tick`` wall seconds of work; time it could not catch up is dropped (and
    counted), so a slow device shows a real-time factor below one instead of an ever-growing
    backlog. In fast mode each ``advance`` simply works for ``max_tick``. Windows of
    ``window`` simulated seconds end exactly on step boundaries, one ``Window`` each.
    """

    twin: Twin
    realtime: bool = True
    window: float = 1.0
    """Accumulation window [s of simulated time] for grids and sound levels."""
    max_tick: float = 0.1
    """Most wall-clock time one ``advance`` works [s]."""
    belt: str | None = None
    """Belt the belt-speed input drives (None: the belt the first feeder loads)."""
    inputs: dict[str, InputChannel] = field(default_factory=dict)
    clock: object = time.monotonic
    offsets: list = field(default_factory=list)
    """Per other world of the batch: offsets added to each plant input there (an ensemble's
    members, ``ensemble.live_members``), {input: offset in its unit}; none: the plant's."""

    def __post_init__(self):
        if not (math.isfinite(self.window) and self.window > 0):
            raise ValueError(f"window must be a positive number of seconds, got {self.window}")
        batch = self.twin.batch
        if batch is not None and self.twin.world != 0:
            raise ValueError("a live batch is driven through its world 0")
        self.others = [] if batch is None else list(batch.twins[1:])
        """The batch's other worlds: the same plant inputs drive them."""
        scene = self.twin.scene
        if self.belt is None:
            self.belt = scene.fed_belt()
        self._window_steps = max(int(round(self.window / self.twin.dt)), 1)
        self._steps_in_window = 0
        self._step_cost = None  # wall seconds per step, measured
        self._wall_anchor = None  # wall time matched to _sim_anchor
        self._sim_anchor = 0.0
        self.lag_dropped = 0.0
        self._last_rates = None
        values = {
            "belt_speed": self.belt_speed(),
            "moisture": self.moisture(),
            "feed_rate": self.feed_rate(),
        }
        for other in self.others:  # every world must take each input the first takes
            belts = [w.name for w in other.scene.walls if w.kind == "belt"]
            if self.belt is not None and self.belt not in belts:
                raise ValueError(
                    f"world {other.world} ({other.scene.name}) has no belt {self.belt}"
                )
        for name, (unit, low, high) in INPUT_RANGES.items():
            if name == "moisture":
                high = min(high, *(t.scene.liquid.max_moisture for t in (self.twin, *self.others)))
            self.inputs.setdefault(name, InputChannel(name, unit, low, high, values[name]))

    # --------------------------------------------------------------------------- inputs
    def belt_speed(self) -> float:
        """Surface speed [m/s] of the driven belt (0 when the scene has none)."""
        walls = [w for w in self.twin.scene.walls if w.kind == "belt"]
        driven = [w for w in walls if self.belt in (None, w.name)]
        return self.twin.belt_speed(driven[0].name) if driven else 0.0

    def moisture(self) -> float:
        """Moisture [wt %] of the fed material (of the first material without feeders)."""
        scene = self.twin.scene
        index = scene.feeders[0].material if scene.feeders else 0
        return self.twin.moisture(index)

    def feed_rate(self) -> float:
        """Total mass flow of the feeders [t/h]."""
        return self.twin.feed_rate() / TONNES_PER_HOUR

    def offer(self, name: str, value: float) -> str:
        """Check and apply one input value; returns "" or why it was rejected (the last good
        value then stays in force)."""
        channel = self.inputs[name]
        channel.received_at = self.clock()
        value = float(value)
        reason = channel.check(value)
        if not reason:
            try:
                for twin, offset in zip(self.worlds(), self._offsets(name), strict=True):
                    # every world under the plant's inputs (an ensemble member's offset added)
                    there = value + offset if name == "belt_speed" else max(value + offset, 0.0)
                    if name == "belt_speed":
                        twin.set_belt_speed(there, self.belt)
                    elif name == "moisture":
                        twin.set_moisture(min(there, twin.scene.liquid.max_moisture))
                    else:
                        twin.set_feed_rate(there)
            except ValueError as exc:
                reason = f"{name} {value:g} {channel.unit}: {exc}"
        if reason:
            channel.reject(reason)
            return reason
        channel.accepted += 1
        channel.value = value
        return ""

    def worlds(self) -> list[Twin]:
        """Every world the inputs drive: the twin, then the batch's others."""
        return [self.twin, *self.others]

    def _offsets(self, name: str) -> list[float]:
        rows = self.offsets or [{}] * len(self.others)
        return [0.0, *(row.get(name, 0.0) for row in rows)]

    def input_age(self) -> float:
        """Wall seconds since the newest input arrived (inf when none has)."""
        now = self.clock()
        return min(c.age(now) for c in self.inputs.values())

    def stale_inputs(self, timeout: float) -> list[str]:
        """Inputs that have been received before but not for ``timeout`` wall seconds."""
        now = self.clock()
        return [c.name for c in self.inputs.values() if c.stale(now, timeout)]

    # --------------------------------------------------------------------------- time
    def start(self) -> None:
        """Anchor simulated time to the wall clock now (also after a pause)."""
        self._wall_anchor = self.clock()
        self._sim_anchor = self.twin.time
        self._last_rates = (self._wall_anchor, self.twin.time, self.twin.state.step_count)

    def wall_of(self, sim_time: float) -> float:
        """Wall time [s, of ``clock``] that simulated instant ``sim_time`` stands for."""
        return self._wall_anchor + (sim_time - self._sim_anchor)

    def advance(self) -> list[Window]:
        """One tick of work; returns the windows that ended during it."""
        if self._wall_anchor is None:
            self.start()
        twin = self.twin
        begin = self.clock()
        budget = self.max_tick
        if self.realtime:
            owed = int((begin - self.wall_of(twin.time)) / twin.dt)
            if owed <= 0:
                return []
            if not self._step_cost:
                steps = 1  # until a step has been timed, one measures the cost (drops nothing)
            else:
                steps = max(1, min(owed, int(budget / self._step_cost)))
                # Further behind than one tick can catch up: drop the rest, honestly counted.
                dropped = (owed - steps) * twin.dt
                self.lag_dropped += dropped
                self._wall_anchor += dropped
        else:
            steps = max(1, int(budget / self._step_cost)) if self._step_cost else 1
        windows = []
        while steps > 0:
            done, window = self._chunk(steps)
            windows += window
            steps -= done
            if self.clock() - begin > 2.0 * budget:
                break  # a cost estimate far off (first steps, a rebuild): end the tick
        return windows

    def _chunk(self, steps: int) -> tuple[int, list[Window]]:
        """Up to ``steps`` steps, stopping at the end of the current window."""
        twin = self.twin
        chunk = min(steps, self._window_steps - self._steps_in_window)
        t0 = self.clock()
        twin.step(chunk)
        cost = (self.clock() - t0) / chunk
        self._step_cost = cost if self._step_cost is None else 0.5 * (self._step_cost + cost)
        self._steps_in_window += chunk
        if self._steps_in_window < self._window_steps:
            return chunk, []
        self._steps_in_window = 0
        start = twin.time - self._window_steps * twin.dt
        others = [t.frame() for t in self.others]
        return chunk, [Window(twin.frame(), start, twin.time, others)]

    def rates(self) -> Rates:
        """Real-time factor and step rate since the last call (or since ``start``)."""
        now, sim, steps = self.clock(), self.twin.time, self.twin.state.step_count
        if self._last_rates is None:
            self._last_rates = (now, sim, steps)
        wall0, sim0, steps0 = self._last_rates
        self._last_rates = (now, sim, steps)
        elapsed = max(now - wall0, 1e-9)
        return Rates(
            float((sim - sim0) / elapsed),
            float((steps - steps0) / elapsed),
            float(self.lag_dropped),
        )
