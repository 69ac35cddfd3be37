"""Beside the plant's own sensors: measured signals against the twin's predictions, the
acoustic model's free constant tracked online, and hold-up read from the twin's own state.

No ROS and no physics: the node hands in each accumulation window's predictions and the
measured values received during it, all in simulated time (which is the plant's time in a
live run), and publishes the verdicts in /diagnostics and TwinStatus.

A verdict's level is OK, WARN or ERROR. A disagreement must persist for ``hold`` seconds
before the level rises, and the level falls back to OK only once the disagreement has been
gone for ``hold`` seconds too, so one chaotic window neither raises nor clears an alarm.
"""

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

LEVELS = ("OK", "WARN", "ERROR")


@dataclass
class Verdict:
    """A monitor's state: ``level`` (OK, WARN, ERROR), a message naming the sensor, the size
    of the disagreement and since when, ``since`` [s, simulated] the level has held, and the
    figures behind it (``values``, for /diagnostics)."""

    name: str
    level: str = "OK"
    message: str = "no data yet"
    since: float = 0.0
    values: dict = field(default_factory=dict)


def worst(verdicts: list[Verdict]) -> Verdict | None:
    """The verdict with the highest level (the first of those), None for none."""
    return max(verdicts, key=lambda v: LEVELS.index(v.level), default=None)


class Debounce:
    """A level that must be asked for ``hold`` seconds running before it is taken, and a
    lower one likewise before the level falls."""

    def __init__(self, hold: float):
        self.hold = float(hold)
        self.level = "OK"
        self.since = 0.0
        self._asked = "OK"
        self._asked_since = 0.0

    def ask(self, level: str, time: float) -> str:
        """The level in force at ``time`` [s] when ``level`` is what the data says now."""
        if level != self._asked:
            self._asked, self._asked_since = level, time
        # Window ends fall on whole steps, so a window is its span to within half a step: a
        # hold of whole windows must not miss by that.
        if level != self.level and time - self._asked_since >= self.hold * (1.0 - 1e-3):
            self.level, self.since = level, self._asked_since
        return self.level


class Residual:
    """One measured signal against the twin's prediction, window by window.

    Each window's residual is the mean of the values measured in it minus the prediction
    (the last value measured stands where none arrived, until ``stale`` seconds old). The
    running bias is that residual averaged with time constant ``tau`` [s]. WARN when the
    window's |residual| reaches ``warn``, ERROR at ``error``, both after ``hold`` seconds.

    Args:
        name: the sensor, as messages name it (``sound mic_hood``, ``outflow``).
        unit: of the values (``dB(A)``, ``t/h``).
        warn, error: |residual| thresholds, in ``unit``.
        hold: seconds a level must be asked before it is taken (and before it clears).
        tau: time constant [s] of the running bias.
        stale: seconds after the last measured value beyond which the comparison pauses.
    """

    def __init__(self, name, unit, warn, error, hold, tau=30.0, stale=5.0):
        if not 0 < warn <= error:
            raise ValueError(f"{name}: need 0 < warn <= error, got {warn}, {error}")
        self.name, self.unit = name, unit
        self.warn, self.error, self.tau, self.stale = warn, error, tau, stale
        self._debounce = Debounce(hold)
        self.bias = 0.0
        self._last = None  # (time, value) of the newest measured value
        self.verdict = Verdict(name)

    def measured(self, time: float, value: float) -> None:
        """A measured value received at simulated ``time`` [s]."""
        self._last = (float(time), float(value))

    def window(self, start: float, end: float, values: list[float], predicted: float) -> Verdict:
        """Compare the values measured in [start, end] [s] with the window's prediction."""
        if values:
            measured = float(np.mean(values))
        elif self._last is not None and end - self._last[0] <= self.stale:
            measured = self._last[1]
        else:
            since = "never" if self._last is None else f"not since t={self._last[0]:.1f} s"
            self.verdict = Verdict(
                self.name, self._debounce.level, f"{self.name}: no measured value ({since})",
                self._debounce.since, {"predicted": predicted},
            )  # fmt: skip
            return self.verdict
        residual = measured - predicted
        weight = 1.0 - math.exp(-(end - start) / self.tau)
        self.bias += weight * (residual - self.bias)
        asked = "ERROR" if abs(residual) >= self.error else "WARN"
        asked = "OK" if abs(residual) < self.warn else asked
        level = self._debounce.ask(asked, end)
        text = (
            f"{self.name}: measured {measured:.1f} {self.unit} against predicted "
            f"{predicted:.1f} ({residual:+.1f} {self.unit}; bias {self.bias:+.1f})"
        )
        if level != "OK":
            text += f" since t={self._debounce.since:.1f} s"
        values = {
            "measured": measured,
            "predicted": predicted,
            "residual": residual,
            "bias": self.bias,
            "unit": self.unit,
            "since_s": self._debounce.since,
        }
        self.verdict = Verdict(self.name, level, text, self._debounce.since, values)
        return self.verdict


class GainTracker:
    """The acoustic model's free constant tracked online from measured levels.

    The state is the offset x [dB] to add to the calibrated ``sensors.sound_gain_db``: a
    scalar Kalman filter whose x walks at random by ``drift`` dB per square-root hour and
    whose measurements z = measured - predicted level (one per microphone and window) carry
    ``noise`` dB of error. x stays within +- ``bound`` dB of the calibration. A measurement
    whose innovation exceeds ``gate`` standard deviations is not absorbed: it is counted,
    and when such windows persist for ``hold`` seconds the tracker raises an ERROR (a
    microphone that fails, a chute that blocks, or a real change the calibration must see).

    Args:
        drift: random-walk rate [dB / sqrt(h)].
        noise: one measurement's standard deviation [dB].
        bound: largest |x| [dB].
        gate: innovations beyond this many standard deviations are rejected.
        hold: seconds of rejections before the alarm (and of acceptance before it clears).
        sigma0: the initial standard deviation of x [dB].
    """

    def __init__(self, drift=1.0, noise=1.0, bound=6.0, gate=3.0, hold=5.0, sigma0=1.0):
        self.q = drift**2 / 3600.0  # variance per second
        self.r = noise**2
        self.bound, self.gate = bound, gate
        self.x, self.p = 0.0, sigma0**2
        self.innovation, self.rejected, self.accepted = 0.0, 0, 0
        self._time = None
        self._period = 1.0  # [s] between the last two measurement times
        self._debounce = Debounce(hold)
        self.verdict = Verdict("acoustic gain", message="no measured level yet")

    @property
    def sigma(self) -> float:
        """The standard deviation of x [dB]."""
        return math.sqrt(self.p)

    def steady_variance(self) -> float:
        """The variance of x [dB^2] after a filter step, once the filter has settled at one
        measurement every T s: the positive root of the Riccati equation
        P = (P + q T) r / (P + q T + r), with T the period between the last two."""
        qt = self.q * self._period
        return 0.5 * (-qt + math.sqrt(qt * qt + 4.0 * qt * self.r))

    def update(self, time: float, z: float) -> bool:
        """Fold in one measurement z = measured - predicted [dB] at simulated ``time`` [s];
        returns whether it was absorbed."""
        if self._time is not None and time > self._time:
            self._period = time - self._time
            self.p += self.q * self._period
        self._time = time if self._time is None else max(time, self._time)
        s = self.p + self.r
        self.innovation = z - self.x
        if abs(self.innovation) > self.gate * math.sqrt(s):
            self.rejected += 1
            self._judge("ERROR", time)
            return False
        k = self.p / s
        self.x = min(max(self.x + k * self.innovation, -self.bound), self.bound)
        self.p *= 1.0 - k
        self.accepted += 1
        self._judge("WARN" if abs(self.x) >= self.bound else "OK", time)
        return True

    def _judge(self, asked: str, time: float) -> None:
        level = self._debounce.ask(asked, time)
        since = self._debounce.since
        if level == "ERROR":
            text = (
                f"acoustic gain: measured levels {self.innovation:+.1f} dB from the tracked "
                f"prediction (gate {self.gate:g} sigma = "
                f"{self.gate * math.sqrt(self.p + self.r):.1f} dB) since t={since:.1f} s: "
                "not absorbed"
            )
        elif level == "WARN":
            text = f"acoustic gain at its bound {self.x:+.1f} dB since t={since:.1f} s"
        else:
            text = f"acoustic gain {self.x:+.2f} +- {self.sigma:.2f} dB"
        self.verdict = Verdict("acoustic gain", level, text, since, self.state())

    def state(self) -> dict:
        return {
            "offset_db": self.x,
            "sigma_db": self.sigma,
            "innovation_db": self.innovation,
            "accepted": self.accepted,
            "rejected": self.rejected,
        }


class MassBalance:
    """Hold-up and blockage from the twin's own state, over the last ``span`` s of windows.

    Each window gives the mass fed, the mass out through the outlets, the mass held in the
    domain and in each watched region. Over the span: the held mass's growth as a share of
    the mass fed (a line fitted in time), the outflow as a share of the inflow, and each
    region's growth likewise. With the feed steady (within 10 % over the span), WARN when
    the held mass grows by more than ``rise`` of the feed, or a region by more than
    ``region_rise``; WARN when the outflow falls below ``outflow_warn`` of the inflow,
    ERROR below ``outflow_error``. The windows of the first ``warmup`` seconds (the chute
    filling) are never judged, and nothing is judged while the feed is under ``min_feed``
    kg/s.
    """

    def __init__(
        self,
        span=5.0,
        warmup=3.0,
        rise=0.15,
        region_rise=0.1,
        outflow_warn=0.7,
        outflow_error=0.3,
        hold=2.0,
        min_feed=0.01,
    ):
        self.span, self.warmup, self.rise, self.region_rise = span, warmup, rise, region_rise
        self.outflow_warn, self.outflow_error, self.min_feed = (
            outflow_warn,
            outflow_error,
            min_feed,
        )
        self._rows = deque()
        self._hold = hold
        self._debounce: dict[str, Debounce] = {}
        self.verdicts: list[Verdict] = []

    def window(self, end, fed_kg, out_kg, held_kg, feed_rate, regions: dict) -> list[Verdict]:
        """One window's totals at its ``end`` [s]: mass fed and out so far [kg], held now
        [kg], the feed rate in force [kg/s] and each region's mass now [kg]."""
        if end >= self.warmup:  # the filling chute's windows are never judged
            self._rows.append((end, fed_kg, out_kg, held_kg, feed_rate, dict(regions)))
        while self._rows and end - self._rows[0][0] > self.span + 1e-9:
            self._rows.popleft()
        names = ["hold-up", "outflow balance", *(f"region {r}" for r in regions)]
        first, last = (self._rows[0], self._rows[-1]) if self._rows else (None, None)
        elapsed = last[0] - first[0] if self._rows else 0.0
        if elapsed < 0.5 * self.span or len(self._rows) < 3:
            why = f"warming up (judged from t={self.warmup + 0.5 * self.span:.1f} s)"
            self.verdicts = [self._verdict(n, "OK", why, end, {}) for n in names]
            return self.verdicts
        rates = [row[4] for row in self._rows]
        fed = last[1] - first[1]
        if min(rates) < self.min_feed or max(rates) > 1.1 * min(rates) or fed <= 0.0:
            why = f"feed not steady over the last {self.span:g} s: not judged"
            self.verdicts = [self._verdict(n, "OK", why, end, {}) for n in names]
            return self.verdicts
        times = np.array([row[0] for row in self._rows])
        feed = fed / elapsed  # kg/s
        held_rate = _slope(times, [row[3] for row in self._rows])
        share = held_rate / feed
        out_share = (last[2] - first[2]) / fed
        out = []
        asked = "WARN" if share > self.rise else "OK"
        out.append(
            self._verdict(
                "hold-up",
                asked,
                f"mass held in the chute rising at {share:.0%} of the feed "
                f"({held_rate:.2f} kg/s, now {last[3]:.0f} kg)",
                end,
                {"held_kg": last[3], "held_rate_kg_s": held_rate, "share_of_feed": share},
            )
        )
        asked = "ERROR" if out_share < self.outflow_error else "WARN"
        asked = "OK" if out_share >= self.outflow_warn else asked
        out.append(
            self._verdict(
                "outflow balance",
                asked,
                f"the twin's outflow {out_share:.0%} of its inflow over the last {elapsed:.1f} s "
                f"({(last[2] - first[2]) / elapsed * 3.6:.0f} of {feed * 3.6:.0f} t/h)",
                end,
                {"outflow_share": out_share, "inflow_t_per_h": feed * 3.6},
            )
        )
        for name, mass in last[5].items():
            rate = _slope(times, [row[5].get(name, 0.0) for row in self._rows])
            asked = "WARN" if rate / feed > self.region_rise else "OK"
            out.append(
                self._verdict(
                    f"region {name}",
                    asked,
                    f"region {name} filling at {rate / feed:.0%} of the feed "
                    f"({rate:.2f} kg/s, now {mass:.0f} kg)",
                    end,
                    {"mass_kg": mass, "rate_kg_s": rate, "share_of_feed": rate / feed},
                )
            )
        self.verdicts = out
        return out

    def _verdict(self, name, asked, text, time, values) -> Verdict:
        debounce = self._debounce.setdefault(name, Debounce(self._hold))
        level = debounce.ask(asked, time)
        if level != "OK":
            text += f" since t={debounce.since:.1f} s"
        return Verdict(name, level, text, debounce.since, values)


def _slope(t: np.ndarray, y) -> float:
    """Least-squares slope of y against t."""
    t = np.asarray(t, float) - np.mean(t)
    y = np.asarray(y, float)
    return float(np.sum(t * (y - y.mean())) / max(np.sum(t * t), 1e-300))
