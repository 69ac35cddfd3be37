"""Scene files and meshes to a model (trimesh lives here)."""

from .reader import SceneError, find_scene
from .scene import Scene, load_scene

__all__ = ["Scene", "SceneError", "find_scene", "load_scene"]
