"""dem_twin.monitor: the comparisons with the plant's sensors, the online acoustic gain and
the hold-up alarms, against closed forms and the cases they exist for."""

import math

import numpy as np
import pytest

from dem_twin.monitor import Debounce, GainTracker, MassBalance, Residual, worst


def test_debounce_takes_a_level_only_after_it_is_asked_for_the_hold():
    d = Debounce(hold=2.0)
    assert [d.ask(level, t) for t, level in [(0, "WARN"), (1, "WARN"), (1.5, "OK")]] == [
        "OK",
        "OK",
        "OK",
    ]  # 1.5 s of WARN: not raised
    assert d.ask("WARN", 3.0) == "OK" and d.ask("WARN", 5.0) == "WARN" and d.since == 3.0
    assert d.ask("OK", 6.0) == "WARN" and d.ask("OK", 8.0) == "OK" and d.since == 6.0


def test_bias_follows_a_constant_residual_with_its_time_constant():
    """bias(t) = c (1 - exp(-t / tau)) for a residual c from t = 0, window by window."""
    r = Residual("sound mic", "dB(A)", warn=3.0, error=6.0, hold=1.0, tau=10.0)
    for k in range(40):
        r.window(0.5 * k, 0.5 * (k + 1), [92.0], 90.0)
    assert r.bias == pytest.approx(2.0 * (1.0 - math.exp(-20.0 / 10.0)), rel=1e-9)
    assert r.verdict.level == "OK"  # 2 dB < warn


def test_residual_raises_names_the_sensor_and_clears():
    r = Residual("sound mic_hood", "dB(A)", warn=3.0, error=6.0, hold=2.0)
    levels = []
    for k in range(20):
        measured = 80.0 if 4 <= k < 12 else 90.5  # 10 dB low from t = 4 to 12 s
        levels.append(r.window(k, k + 1.0, [measured], 90.0).level)
    assert levels[:6] == ["OK"] * 6  # t = 5, 6: the drop not yet held 2 s
    assert levels[6:12] == ["ERROR"] * 6  # from t = 7 (asked since 5)
    assert levels[-1] == "OK"
    r2 = Residual("sound mic_hood", "dB(A)", warn=3.0, error=6.0, hold=2.0)
    for k in range(8):
        v = r2.window(k, k + 1.0, [80.0], 90.0)
    assert v.level == "ERROR" and "mic_hood" in v.message and "-10.0 dB(A)" in v.message
    assert "since t=1.0 s" in v.message


def test_residual_holds_the_last_value_until_stale():
    r = Residual("outflow", "t/h", warn=50.0, error=100.0, hold=0.0, stale=2.0)
    r.measured(0.5, 0.0)
    assert r.window(0.0, 1.0, [], 200.0).level == "ERROR"  # the belt scale reads 0
    assert "no measured value" in r.window(3.0, 4.0, [], 200.0).message


def test_kalman_gain_settles_at_the_riccati_variance_and_tracks_a_random_walk():
    """Monte Carlo: the true offset walks with the filter's own drift; over many windows
    the filter's error variance equals its settled variance P (Riccati), and its error
    is unbiased."""
    rng = np.random.default_rng(7)
    drift, noise, period = 30.0, 1.5, 1.0  # fast drift so the walk matters
    errors = []
    for _ in range(40):
        g = GainTracker(drift=drift, noise=noise, bound=1e9, gate=1e9, sigma0=1.0)
        truth = 0.0
        for k in range(300):
            truth += rng.normal(0.0, drift * math.sqrt(period / 3600.0))
            g.update(k * period, truth + rng.normal(0.0, noise))
        errors.append(g.x - truth)
    p = g.steady_variance()
    assert g.p == pytest.approx(p, rel=1e-6)
    var = np.var(errors, ddof=1)
    # chi-square band of a variance from 40 samples: about +-45 % at 95 %
    assert 0.55 * p < var < 1.6 * p, (var, p)
    assert abs(np.mean(errors)) < 3.0 * math.sqrt(p / 40)


def test_a_jump_beyond_the_gate_is_not_absorbed_but_raises_an_alarm():
    g = GainTracker(drift=1.0, noise=1.5, bound=6.0, gate=3.0, hold=5.0)
    rng = np.random.default_rng(1)
    for k in range(60):
        g.update(float(k), 1.0 + rng.normal(0.0, 1.5))
    settled = g.x
    assert abs(settled - 1.0) < 1.0 and g.verdict.level == "OK"
    for k in range(60, 70):  # the level falls by 15 dB (a blocked chute, a dead microphone)
        g.update(float(k), -14.0 + rng.normal(0.0, 1.5))
    assert g.x == settled and g.rejected == 10
    assert g.verdict.level == "ERROR" and "not absorbed" in g.verdict.message
    assert "since t=60.0 s" in g.verdict.message
    for k in range(70, 80):
        g.update(float(k), 1.0 + rng.normal(0.0, 1.5))
    assert g.verdict.level == "OK"


def test_the_tracked_gain_stays_within_its_bound():
    g = GainTracker(drift=100.0, noise=0.5, bound=2.0, gate=1e9, hold=0.0)
    for k in range(100):
        g.update(float(k), 0.1 * k)  # a level drifting up 10 dB
    assert g.x == 2.0 and g.verdict.level == "WARN"


def steady(balance, times, held, out_share=1.0, feed=10.0, regions=None):
    """Windows of a chute fed ``feed`` kg/s, its held mass ``held(t)``."""
    v = []
    for t in times:
        fed = feed * t
        out = fed - held(t) if out_share is None else out_share * fed
        v = balance.window(t, fed, out, held(t), feed, regions(t) if regions else {})
    return v


def test_mass_balance_is_quiet_at_steady_flow_and_warns_on_hold_up():
    times = np.arange(0.5, 20.01, 0.5)
    quiet = steady(MassBalance(span=5.0, warmup=3.0), times, lambda t: 50.0)
    assert [v.level for v in quiet] == ["OK", "OK"]
    rising = MassBalance(span=5.0, warmup=3.0, rise=0.15, outflow_warn=0.7, hold=2.0)
    v = steady(rising, times, lambda t: 50.0 + 3.0 * t, out_share=None)  # 30 % of 10 kg/s
    byname = {x.name: x for x in v}
    assert byname["hold-up"].level == "WARN"
    assert byname["hold-up"].values["share_of_feed"] == pytest.approx(0.3, rel=1e-6)
    assert byname["outflow balance"].level == "OK"  # 70 % of the inflow still leaves


def test_mass_balance_errors_when_the_outflow_stops_and_watches_regions():
    times = np.arange(0.5, 20.01, 0.5)
    box = MassBalance(span=5.0, warmup=3.0, region_rise=0.1, outflow_error=0.3, hold=1.0)
    v = steady(
        box, times, lambda t: 50.0 + 10.0 * t, out_share=None,
        regions=lambda t: {"rock_box": 5.0 + 2.0 * t},
    )  # fmt: skip
    byname = {x.name: x for x in v}
    balance = byname["outflow balance"]
    assert balance.level == "ERROR" and "outflow 0% of its inflow" in balance.message
    assert byname["region rock_box"].level == "WARN"
    assert byname["region rock_box"].values["rate_kg_s"] == pytest.approx(2.0)


def test_mass_balance_judges_nothing_while_warming_up_or_at_a_changing_feed():
    box = MassBalance(span=5.0, warmup=8.0, hold=0.0)
    v = steady(box, np.arange(0.5, 7.6, 0.5), lambda t: 10.0 * t, out_share=0.0)
    assert all(x.level == "OK" and "warming up" in x.message for x in v)
    box = MassBalance(span=5.0, warmup=1.0, hold=0.0)
    for t in np.arange(0.5, 10.01, 0.5):
        v = box.window(t, 10.0 * t, 0.0, 10.0 * t, 5.0 + t, {})  # the feed ramps
    assert all(x.level == "OK" and "not steady" in x.message for x in v)


def test_worst_picks_the_highest_level():
    from dem_twin.monitor import Verdict

    v = [Verdict("a", "OK"), Verdict("b", "ERROR"), Verdict("c", "WARN")]
    assert worst(v).name == "b" and worst([]) is None


def test_a_hold_of_whole_windows_is_taken_when_the_windows_are_a_step_short():
    """Windows end on whole steps: 0.5 s windows of 13,557 steps of 3.688e-5 s are 0.49998 s
    each, and two of them must still count as a hold of 1 s."""
    d = Debounce(hold=1.0)
    window = 13557 * 3.688e-5
    assert [d.ask("ERROR", k * window) for k in (11, 12, 13)] == ["OK", "OK", "ERROR"]


def test_hold_up_alarms_clear_once_the_chute_runs_steady_again():
    """The chute holds up from 8 to 14 s (held mass and the rock box growing, half the feed
    leaving), then runs clear at a steady hold-up: each alarm raised clears after its hold."""
    box = MassBalance(span=4.0, warmup=2.0, rise=0.15, region_rise=0.1, hold=1.0)
    feed, held, out, region, fed = 10.0, 50.0, 0.0, 5.0, 0.0
    seen = {}
    for k in range(1, 61):
        t, dt = 0.5 * k, 0.5
        growing = 8.0 < t <= 14.0
        fed += feed * dt
        leaving = 0.5 * feed if growing else feed
        out += leaving * dt
        held += (feed - leaving) * dt
        region += 3.0 * dt if growing else 0.0
        for v in box.window(t, fed, out, held, feed, {"rock_box": region}):
            seen.setdefault(v.name, []).append((t, v.level))
    for name, raised in (("hold-up", "WARN"), ("region rock_box", "WARN"),
                         ("outflow balance", "WARN")):  # fmt: skip
        levels = [lv for _, lv in seen[name]]
        assert raised in levels, name
        first = next(t for t, lv in seen[name] if lv == raised)
        assert 9.0 <= first <= 12.0, (name, first)  # the span must see enough of it
        assert levels[-1] == "OK" and levels.index(raised) < len(levels) - 1
