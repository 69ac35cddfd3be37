"""dem_twin: a live DEM digital twin of conveyor transfer chutes.

Public interface: ``load_scene`` (validated scenes) and ``Twin`` (a running simulation).
They load lazily, so ``dem_twin.core`` (warp and numpy only) imports without the scene
layer's dependencies (yaml, trimesh): the GPU benchmark machine has only warp and numpy.
"""

__all__ = ["SceneError", "Twin", "load_scene"]


def __getattr__(name: str):
    if name in ("load_scene", "SceneError"):
        from . import scene

        return getattr(scene, name)
    if name == "Twin":
        from .twin import Twin

        return Twin
    raise AttributeError(f"module 'dem_twin' has no attribute {name!r}")
