"""Every dependency is pinned exactly, in agreement everywhere it is written, and installed.

requirements*.txt name what the project asks for, constraints.txt (made by `make lock`) pins
all they pull in, and dem_msgs/pyproject.toml repeats the build pins for isolated builds.

Reference: ROS_FROM_PYPI.md (ros-jazzy-* names pin Jazzy; plain ros-* resolve to Kilted).
"""

import re
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^(?P<name>[A-Za-z0-9][A-Za-z0-9._-]*)==(?P<version>[A-Za-z0-9.+!-]+)$")


def normalize(name: str) -> str:
    """PEP 503 name normalisation (PyYAML == pyyaml, scikit_build_core == scikit-build-core)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def requirement_lines(path: Path) -> list[str]:
    """The requirement lines of a requirements file, without comments and -r includes."""
    lines = [line.split("#")[0].strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line and not line.startswith("-r ")]


def pins(lines: list[str]) -> dict[str, str]:
    """Parses `name==version` lines into {normalized name: version}; fails on anything else."""
    parsed = {}
    for line in lines:
        match = PIN.match(line)
        assert match, f"not an exact pin: {line!r}"
        parsed[normalize(match["name"])] = match["version"]
    return parsed


def locked() -> dict[str, str]:
    """The pins of constraints.txt."""
    return pins(requirement_lines(ROOT / "constraints.txt"))


def build_requires() -> list[str]:
    """dem_msgs/pyproject.toml's build-system.requires."""
    with open(ROOT / "dem_msgs" / "pyproject.toml", "rb") as file:
        return tomllib.load(file)["build-system"]["requires"]


@pytest.mark.parametrize("source", ["requirements.txt", "requirements-dev.txt", "pyproject"])
def test_requirements_are_exact_and_locked(source: str) -> None:
    """Each requirement is `name==version` and constraints.txt holds the same version."""
    lines = build_requires() if source == "pyproject" else requirement_lines(ROOT / source)
    lock = locked()
    for name, version in pins(lines).items():
        assert lock.get(name) == version, f"{source}: {name}=={version}, lock: {lock.get(name)}"


def test_ros_wheels_are_jazzy() -> None:
    """ROS wheels are asked for by their ros-jazzy-* names only."""
    asked = [*requirement_lines(ROOT / "requirements.txt"), *build_requires()]
    asked += requirement_lines(ROOT / "requirements-dev.txt")
    ros = [line for line in asked if line.startswith("ros-")]
    assert ros and all(line.startswith("ros-jazzy-") for line in ros), ros


def test_build_pins_are_installed_by_setup() -> None:
    """The Makefile builds dem_msgs without isolation: requirements cover its build pins."""
    installed = pins(requirement_lines(ROOT / "requirements.txt"))
    installed |= pins(requirement_lines(ROOT / "requirements-dev.txt"))
    for name, version in pins(build_requires()).items():
        assert installed.get(name) == version, name


def test_venv_matches_lock() -> None:
    """Every locked distribution is installed at its locked version."""
    wrong = {}
    for name, version in locked().items():
        try:
            installed = metadata.version(name)
        except metadata.PackageNotFoundError:
            installed = None
        if installed != version:
            wrong[name] = (version, installed)
    assert not wrong, f"(locked, installed): {wrong}; run `make setup`"
