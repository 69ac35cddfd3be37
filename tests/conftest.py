"""Suite-wide settings. `make test` runs the suite on two pytest-xdist workers (one per core
of the CI machine): the tests that start processes (the node, players, Ray, worker pools, a
viewer server) or use ROS share one worker and run in turn, so that no two of them compete
for the cores and ROS domains at once; the rest (the physics core, scenes, calibration
searches, sinks) run on the other beside them."""

from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SERIAL = (
    "ros/",
    "test_cli.py",
    "test_live.py",
    "test_sweep.py",
    "bench/test_speed_error.py",
    "sinks/test_mcap_record.py",
    "sinks/test_rerun_view.py",
)
"""Test files (relative to tests/) that run in one worker, in turn."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        relative = Path(item.path).resolve().relative_to(HERE).as_posix()
        if relative.startswith(SERIAL):
            item.add_marker(pytest.mark.xdist_group("serial"))
