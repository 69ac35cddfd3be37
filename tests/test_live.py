"""The live loop: plant inputs are checked before they reach the twin, and simulated time is
paced to a clock. The clock here is a fake one that the twin's steps advance by a chosen cost
per step, so a fast and a slow device can be stood in for exactly: the reference is plain
arithmetic (a device needing c seconds per step of dt can hold dt / c of real time)."""

import math

import numpy as np
import pytest

from dem_twin.live import LiveTwin
from dem_twin.resources import shipped_scene
from dem_twin.twin import Twin


class FakeClock:
    """Wall time that moves only when told to (and by each twin step, at ``cost`` s/step)."""

    def __init__(self):
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _live(cost_per_dt: float, realtime: bool = True, window: float = 0.01) -> LiveTwin:
    twin = Twin(shipped_scene("demo_transfer.yaml"))
    clock = FakeClock()
    step = twin.step

    def costly_step(count: int = 1) -> None:
        step(count)
        clock.now += count * cost_per_dt * twin.dt

    twin.step = costly_step
    return LiveTwin(twin, realtime=realtime, window=window, max_tick=0.02, clock=clock)


def _run_for(live: LiveTwin, wall: float, period: float = 0.02) -> list:
    """Tick like the node's timer: every ``period``, or at once when a tick overran."""
    windows = []
    end = live.clock.now + wall
    due = live.clock.now
    while live.clock.now < end:
        live.clock.now = max(live.clock.now, due)
        windows += live.advance()
        due = max(due + period, live.clock.now)
    return windows


def test_bad_inputs_are_rejected_counted_and_the_last_good_value_stays():
    live = _live(0.1)
    twin = live.twin
    assert live.belt == "feed_belt"  # the belt the feeder loads
    assert live.offer("belt_speed", 3.5) == ""
    for bad in (math.nan, math.inf, -math.inf, -1.0, 1e6):
        assert "belt_speed" in live.offer("belt_speed", bad)
    assert "moisture" in live.offer("moisture", 12.0)  # the scene allows up to 10 wt %
    assert "feed_rate" in live.offer("feed_rate", math.nan)
    belt = live.inputs["belt_speed"]
    assert (belt.accepted, belt.rejected, belt.value) == (1, 5, 3.5)
    assert live.inputs["moisture"].rejected == 1
    assert twin.belt_speed("feed_belt") == 3.5
    assert twin.belt_speed("receiving_belt") == 2.5  # another conveyor: untouched
    assert live.offer("moisture", 7.0) == "" and live.moisture() == 7.0
    assert live.offer("feed_rate", 350.0) == ""
    assert live.feed_rate() == pytest.approx(350.0)


def test_staleness_is_reported_after_the_timeout():
    live = _live(0.1)
    assert live.stale_inputs(5.0) == []  # nothing received yet: defaults in force, not stale
    assert math.isinf(live.input_age())
    live.offer("belt_speed", 3.0)
    live.clock.now += 6.0
    live.offer("feed_rate", 200.0)
    assert live.stale_inputs(5.0) == ["belt_speed"]
    assert live.input_age() == pytest.approx(0.0)


def test_a_fast_device_is_paced_to_the_wall_clock():
    """At a tenth of a step's real time per step, simulated time keeps pace, no faster."""
    live = _live(0.1)
    live.start()
    _run_for(live, 0.3)
    start_sim, start_wall = live.twin.time, live.clock.now
    live.rates()
    _run_for(live, 1.0)
    rtf = (live.twin.time - start_sim) / (live.clock.now - start_wall)
    assert rtf == pytest.approx(1.0, abs=0.03)
    assert live.rates().real_time_factor == pytest.approx(rtf, rel=1e-6)
    assert live.lag_dropped == 0.0
    # Outputs describe the wall instant their simulated time stands for, one tick behind.
    assert live.clock.now - live.wall_of(live.twin.time) < 0.03


def test_a_slow_device_reports_its_real_time_factor_and_drops_lag():
    """At four times a step's real time per step the twin holds a quarter of real time, says
    so, and counts the time it gave up instead of building a backlog."""
    live = _live(4.0)
    live.start()
    _run_for(live, 0.3)
    live.rates()
    sim0, wall0, dropped0 = live.twin.time, live.clock.now, live.lag_dropped
    _run_for(live, 2.0)
    rates = live.rates()
    elapsed = live.clock.now - wall0
    assert rates.real_time_factor == pytest.approx(0.25, rel=0.1)
    # Every wall second is either simulated or dropped: no backlog is left owed.
    simulated = live.twin.time - sim0
    assert simulated + (live.lag_dropped - dropped0) == pytest.approx(elapsed, abs=0.05)
    assert live.clock.now - live.wall_of(live.twin.time) < 0.2


def test_windows_tile_simulated_time_and_carry_the_frames():
    live = _live(0.5, realtime=False, window=0.01)
    windows = _run_for(live, 0.5)
    assert len(windows) >= 3
    steps = round(0.01 / live.twin.dt)
    for k, w in enumerate(windows):
        assert w.end - w.start == pytest.approx(steps * live.twin.dt)
        assert w.start == pytest.approx(k * steps * live.twin.dt)
        sensors = w.frame["sensors"]
        assert (sensors["start"], sensors["end"]) == pytest.approx((w.start, w.end))
    energy = sum(w.frame["sensors"]["window"]["impact_energy"].sum() for w in windows)
    cumulative = windows[-1].frame["sensors"]["cumulative"]["impact_energy"].sum()
    np.testing.assert_allclose(energy, cumulative, rtol=1e-5)  # float32 sums


def test_fast_mode_works_a_tick_at_a_time():
    """As fast as possible: each advance does max_tick of work at the measured step cost."""
    live = _live(0.5, realtime=False, window=1.0)
    live.advance()  # measures the cost
    before = live.twin.state.step_count
    live.advance()
    steps = live.twin.state.step_count - before
    assert steps == pytest.approx(0.02 / (0.5 * live.twin.dt), rel=0.01)
