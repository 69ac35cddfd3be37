"""dem_twin.liner: the wear ledger across restarts and the liners' remaining life, against
hand arithmetic."""

import numpy as np
import pytest

from dem_twin.liner import SECONDS_PER_YEAR, WearLedger, geometry_fingerprint


def patches(count=3, shift=0.0, liner=(0.02, 0.02, 0.0)):
    return {
        "centre": np.array([[0.1 * k + shift, 0.0, 1.0] for k in range(count)]),
        "normal": np.tile([0.0, 0.0, 1.0], (count, 1)),
        "area": np.full(count, 0.0025),
        "wall": np.array([0, 0, 1][:count]),
        "liner_thickness": np.array(liner[:count]),
    }


def test_fingerprint_tells_geometries_apart():
    assert geometry_fingerprint(patches()) == geometry_fingerprint(patches())
    assert geometry_fingerprint(patches()) != geometry_fingerprint(patches(shift=1e-5))


def test_life_at_a_constant_rate():
    """A 20 mm liner wearing 10 mm/year, watched for a day: 10 mm/year * 1 day gone, and
    (20 - that) / 10 years left at both rates; the unlined patch has none."""
    ledger = WearLedger(patches(), recent=3600.0)
    rate = np.array([10.0, 5.0, 50.0])
    for _ in range(24):
        ledger.add(rate, 3600.0)
    worn = 10.0 * 86400.0 / SECONDS_PER_YEAR
    assert ledger.depth_mm[0] == pytest.approx(worn)
    life = ledger.life()
    assert life["days_current"][0] == pytest.approx((20.0 - worn) / 10.0 * 365.25)
    assert life["days_mean"][1] == pytest.approx((20.0 - worn / 2) / 5.0 * 365.25)
    assert np.isnan(life["days_current"][2]) and life["first"] == 0


def test_current_and_mean_rates_part_when_the_rate_changes():
    ledger = WearLedger(patches(1, liner=(0.01,)), recent=10.0)
    for _ in range(90):
        ledger.add(np.array([1.0]), 1.0)
    for _ in range(10):
        ledger.add(np.array([11.0]), 1.0)
    assert ledger.current_rate()[0] == pytest.approx(11.0)
    assert ledger.mean_rate()[0] == pytest.approx((90 * 1.0 + 10 * 11.0) / 100.0)
    assert ledger.life()["days_current"][0] < ledger.life()["days_mean"][0]


def test_ledger_survives_a_restart_and_a_new_geometry_starts_anew(tmp_path):
    path = tmp_path / "wear.npz"
    first = WearLedger(patches())
    assert "none yet" in first.load(path)
    first.add(np.array([3.0, 2.0, 1.0]), 100.0)
    first.save(path)
    again = WearLedger(patches())
    assert "continued" in again.load(path)
    np.testing.assert_array_equal(again.depth_mm, first.depth_mm)
    assert again.watched_s == 100.0
    moved = WearLedger(patches(shift=0.01))
    message = moved.load(path)
    assert "another geometry" in message and moved.watched_s == 0.0
    kept = tmp_path / f"wear.npz.{first.fingerprint}"
    assert kept.exists() and not path.exists()  # the old ledger kept, never overwritten


def test_an_unreadable_ledger_is_kept_aside(tmp_path):
    path = tmp_path / "wear.npz"
    path.write_bytes(b"not a ledger")
    ledger = WearLedger(patches())
    assert "unreadable" in ledger.load(path)
    assert (tmp_path / "wear.npz.unreadable").read_bytes() == b"not a ledger"
