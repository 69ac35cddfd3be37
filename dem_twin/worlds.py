"""Worlds: the twins of several scenes stepped together as the worlds of one solver.

A plant engineer's questions come several at once: the chute as built and two design options
under today's inputs, the spread of the wear map over an uncertain moisture, a sweep of belt
speeds. ``Worlds`` runs each as a world of one state on one device: the same launches (and
graphs) step them all, with no contact across worlds. Each world is a ``Twin`` of its own
(``worlds[k]``): its own scene, geometry, materials, live inputs, feeders, sensors and
outputs, on the batch's shared clock. On the CPU a world equals its scene run alone bit for
bit, where the alone run has the batch's capacity (a world gets the largest capacity of the
batch; the spatial sort's order depends on it).

The scenes must share what the step is compiled for and one set of solver options (time step,
skins, lists, domain and outlets): the designs of one chute do. No ROS here.
"""

import dataclasses

from .build import build
from .core import init_device
from .core.model import Model
from .core.solver import Solver
from .scene import Scene, load_scene
from .twin import Twin, advance


class WorldsError(ValueError):
    """Scenes that cannot run as worlds of one solver."""


class Worlds:
    """Twins of ``scenes`` as the worlds of one solver on ``device``.

    Args:
        scenes: ``Scene`` objects, scene file paths or scene dicts (one world each).
        device: "cpu" or "cuda" (or "cuda:N").

    Raises:
        WorldsError: two scenes differ in a solver option (naming the scene files and the
            option) or in what the step is compiled for.
    """

    def __init__(self, scenes, device: str = "cpu"):
        init_device(device)
        scenes = [s if isinstance(s, Scene) else load_scene(s) for s in scenes]
        if not scenes:
            raise WorldsError("worlds need at least one scene")
        builts = [build(s) for s in scenes]
        _check_options(scenes, builts)
        models = [Model(b.spec, device) for b in builts]
        capacity = max(b.capacity for b in builts)
        try:
            self.solver = Solver(models, capacity, builts[0].options)
        except ValueError as exc:
            raise WorldsError(f"{_names(scenes)}: {exc}") from None
        self.state = self.solver.state()
        self.twins = [
            Twin.world_of(s, b, self.solver, self.state, k, self)
            for k, (s, b) in enumerate(zip(scenes, builts, strict=True))
        ]
        """One twin per world, in the order of ``scenes``."""

    def __len__(self) -> int:
        return len(self.twins)

    def __getitem__(self, world: int) -> Twin:
        return self.twins[world]

    def __iter__(self):
        return iter(self.twins)

    @property
    def time(self) -> float:
        """Simulated time of every world [s]."""
        return self.twins[0].time

    @property
    def dt(self) -> float:
        """Time step of every world [s]."""
        return self.solver.options.dt

    def step(self, count: int = 1, use_graph: bool | None = None) -> None:
        """Advance every world ``count`` steps, each feeding its own material."""
        advance(self.twins, count, use_graph)

    def run(self, duration: float) -> None:
        """Advance every world ``duration`` simulated seconds (rounded to whole steps)."""
        self.step(self.twins[0].steps_for(duration))


def _name(scene: Scene) -> str:
    return str(scene.source or scene.name)


def _names(scenes) -> str:
    return ", ".join(map(_name, scenes))


def _check_options(scenes: list[Scene], builts) -> None:
    first = dataclasses.asdict(builts[0].options)
    for scene, b in zip(scenes[1:], builts[1:], strict=True):
        for name, value in dataclasses.asdict(b.options).items():
            if value != first[name]:
                raise WorldsError(
                    f"{_name(scene)}: solver option {name} {value} differs from "
                    f"{_name(scenes[0])}'s {first[name]}: worlds share one solver"
                )
