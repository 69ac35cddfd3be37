"""ament_python build of dem_twin.

The version comes from package.xml and the runtime pins from requirements.txt, so each is
written once. data_files follow the ament_python layout: the package marker in the ament
index; package.xml, config/, meshes/ and the demo's input bag under share/dem_twin (pip puts
them under the venv prefix, where ament_index_python finds them with
AMENT_PREFIX_PATH=$VIRTUAL_ENV).
"""

import xml.etree.ElementTree as ET
from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "dem_twin"
HERE = Path(__file__).resolve().parent


def package_version() -> str:
    """Returns the <version> of package.xml, the one place the version is written."""
    return ET.parse(HERE / "package.xml").getroot().findtext("version").strip()


def runtime_requirements() -> list[str]:
    """Returns the exact pins of requirements.txt (comments and blank lines dropped)."""
    lines = (HERE / "requirements.txt").read_text().splitlines()
    return [line.split("#")[0].strip() for line in lines if line.split("#")[0].strip()]


def share_files(*folders: str) -> list[tuple[str, list[str]]]:
    """Returns data_files entries that copy each folder's tree to share/dem_twin/<folder>."""
    entries: dict[str, list[str]] = {}
    for folder in folders:
        for path in sorted((HERE / folder).rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                relative = path.relative_to(HERE)
                target = f"share/{PACKAGE}/{relative.parent.as_posix()}"
                entries.setdefault(target, []).append(relative.as_posix())
    return sorted(entries.items())


setup(
    name=PACKAGE,
    version=package_version(),
    description="Live digital twin of conveyor transfer chutes (GPU DEM in NVIDIA Warp, ROS 2)",
    license="Apache-2.0",
    maintainer="dem_twin maintainers",
    maintainer_email="maintainers@users.noreply.demtwin.example",
    python_requires=">=3.11,<3.14",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (
            f"share/{PACKAGE}/bags",
            ["bags/demo_inputs.mcap", "bags/plant_normal.mcap", "bags/plant_blockage.mcap"],
        ),
        *share_files("config", "meshes"),
    ],
    install_requires=runtime_requirements(),
    zip_safe=True,
    entry_points={"console_scripts": ["dem-twin = dem_twin.cli:main"]},
)
