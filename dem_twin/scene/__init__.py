"""Scene files and meshes to a model (trimesh lives here)."""

from .reader import SceneError
from .scene import Scene, load_scene

__all__ = ["Scene", "SceneError", "load_scene"]
