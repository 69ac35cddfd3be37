"""dem_twin: a live DEM digital twin of conveyor transfer chutes.

Public interface: ``load_scene`` (validated scenes) and ``Twin`` (a running simulation).
"""

from .scene import SceneError, load_scene
from .twin import Twin

__all__ = ["SceneError", "Twin", "load_scene"]
