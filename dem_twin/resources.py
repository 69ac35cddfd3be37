"""Files shipped with the package (scenes, materials, meshes, the demo bag), found in the
source tree or in an installed package's ``share/dem_twin``."""

import sys
from pathlib import Path


def shipped_file(relative: str) -> Path:
    """Path of a file shipped with the package (``config/...``, ``meshes/...``,
    ``bags/demo_inputs.mcap``): the source tree (editable installs and checkouts) or
    ``<prefix>/share/dem_twin/<relative>`` (installed package)."""
    candidates = [
        Path(__file__).resolve().parent.parent / relative,
        Path(sys.prefix) / "share" / "dem_twin" / relative,
    ]
    for path in candidates:
        if path.is_file():
            return path
    raise FileNotFoundError(
        f"shipped file {relative!r} not found in {[str(c) for c in candidates]}"
    )


def shipped_config(relative: str) -> Path:
    """Path of a file shipped in config/."""
    return shipped_file(f"config/{relative}")


def shipped_scene(name: str) -> Path:
    """Path of a scene shipped in config/scenes."""
    return shipped_config(f"scenes/{name}")
