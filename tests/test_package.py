"""dem_twin installs as an ament_python package: it imports, its metadata agrees, and its
share/ files, ament index entries and console script are where ROS tools look for them.

Reference: REP 149 (package.xml format 3) and the ament_python layout (ament_index).
"""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PREFIX = Path(sys.prefix)  # the venv: pip installs data_files and dem_msgs under it

# rosdep keys of package.xml's Python dependencies and the distribution that provides each.
PYTHON_KEYS = {"python3-numpy": "numpy", "python3-yaml": "PyYAML", "python3-pytest": "pytest"}


def manifest(path: Path) -> ET.Element:
    """Returns the root of a package.xml."""
    return ET.parse(path).getroot()


def dependencies(root: ET.Element, *tags: str) -> list[str]:
    """Returns the package names of the given dependency tags of a package.xml."""
    return [element.text.strip() for tag in tags for element in root.iter(tag)]


def distribution_of(key: str) -> str:
    """Maps a rosdep key (python3-numpy, python3-trimesh-pip) to its PyPI distribution."""
    return PYTHON_KEYS.get(key) or key.removeprefix("python3-").removesuffix("-pip")


@pytest.fixture
def ament_env(monkeypatch: pytest.MonkeyPatch) -> None:
    """ament_index_python looks only at AMENT_PREFIX_PATH; the venv is the prefix."""
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(PREFIX))


def test_package_imports_from_this_checkout() -> None:
    """`import dem_twin` resolves to this repository's sources (editable install)."""
    import dem_twin

    assert Path(dem_twin.__file__).resolve().parent == ROOT / "dem_twin"


def test_manifest_is_format_3_ament_python() -> None:
    """package.xml is format 3, names the package dem_twin and builds with ament_python."""
    root = manifest(ROOT / "package.xml")
    assert root.get("format") == "3"
    assert root.findtext("name") == "dem_twin"
    assert root.findtext("export/build_type") == "ament_python"
    assert root.findtext("license") and root.find("maintainer").get("email")


def test_versions_agree() -> None:
    """package.xml, setup.py and the installed distribution carry one version; dem_msgs too."""
    version = manifest(ROOT / "package.xml").findtext("version")
    from_setup = subprocess.run(
        [sys.executable, "setup.py", "--version"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()[-1]
    assert from_setup == version
    assert metadata.version("dem_twin") == version

    msgs_version = manifest(ROOT / "dem_msgs" / "package.xml").findtext("version")
    assert metadata.version("dem-twin-msgs") == msgs_version


def test_manifest_dependencies_are_installed(ament_env: None) -> None:
    """Every dependency package.xml names is installed: ROS ones in the ament index."""
    from ament_index_python.packages import get_package_share_directory

    root = manifest(ROOT / "package.xml")
    names = dependencies(root, "depend", "exec_depend", "test_depend")
    assert "rclpy" in names and "dem_msgs" in names
    for name in names:
        if name.startswith("python3-"):
            assert metadata.version(distribution_of(name)), name
        else:
            assert Path(get_package_share_directory(name), "package.xml").is_file(), name


def test_share_files_are_installed(ament_env: None) -> None:
    """package.xml, config/ and meshes/ are copied to share/dem_twin, and the marker is set."""
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory("dem_twin"))
    assert share == PREFIX / "share" / "dem_twin"
    expected = [ROOT / "package.xml"]
    for folder in ("config", "meshes"):
        expected += [p for p in (ROOT / folder).rglob("*") if p.is_file() and p.name != ".gitkeep"]
    for source in expected:
        installed = share / source.relative_to(ROOT)
        assert installed.is_file(), f"{installed} missing: run `make setup`"
        assert installed.read_bytes() == source.read_bytes(), f"{installed} is stale"


def test_dem_msgs_is_an_interface_package(ament_env: None) -> None:
    """dem_msgs is registered as a rosidl interface package with its four messages."""
    from ament_index_python.packages import get_package_share_directory, get_resource

    share = Path(get_package_share_directory("dem_msgs"))
    for name in ("ImpactEnergyGrid", "SoundLevel", "SoundLevels", "TwinStatus"):
        assert (share / "msg" / f"{name}.msg").is_file(), name
        assert (share / "msg" / f"{name}.idl").is_file(), name
    content, _ = get_resource("rosidl_interfaces", "dem_msgs")
    assert "msg/TwinStatus.idl" in content


def test_console_script() -> None:
    """`dem-twin` is installed beside the venv's python and points at dem_twin.cli:main."""
    (entry_point,) = metadata.entry_points(group="console_scripts", name="dem-twin")
    assert entry_point.value == "dem_twin.cli:main"
    assert os.access(Path(sys.executable).parent / "dem-twin", os.X_OK)
