"""What the launches of one state read besides the state itself, per world: each world's
walls (its model's geometry with its control's belt speeds and wall motion, or the state's
moving pose), its sensors, its anomaly counters with its control's speed limit, and the
graphs captured with them; and the check that the models of a batch of worlds can share one
step."""

import numpy as np
import warp as wp

from .anomalies import Anomalies
from .control import Control
from .model import Model
from .sensors import Sensors
from .state import ANOMALY_FIELDS, State
from .types import Walls

SHARED = (
    "normal_model", "rolling_model", "tangential_model", "capillary_model", "has_walls",
    "moving_mesh",
)  # fmt: skip
"""What the models of one batch must agree on: the step is compiled for them."""
SHARED_SPEC = (
    "gravity", "characteristic_velocity", "rolling_damping", "surface_tension",
    "contact_angle",
)  # fmt: skip
"""The specs' values the step takes once for the whole batch (``StepParams``)."""


def check_worlds(models: list[Model]) -> None:
    """Raise if the models of a batch of worlds cannot share one step (they may differ in
    walls, materials, sensors and grid, not in what the step is compiled for)."""
    first = models[0]
    for k, m in enumerate(models[1:], start=1):
        if m.device != first.device:
            raise ValueError(f"world {k}: model on {m.device}, world 0's on {first.device}")
        for name in SHARED:
            if getattr(m, name) != getattr(first, name):
                raise ValueError(f"world {k}: {name} differs from world 0's")
        for name in SHARED_SPEC:
            a, b = getattr(m.spec, name), getattr(first.spec, name)
            if not np.array_equal(a, b):
                raise ValueError(f"world {k}: {name} {a} differs from world 0's {b}")
        if (m.grid is None) != (first.grid is None):
            raise ValueError(f"world {k}: worlds must all record sensors, or none")


class Binding:
    """What the launches of one (state, controls) pair read, per world, and the graphs
    captured with them."""

    def __init__(self, state: State, controls: list[Control]):
        self.state, self.controls = state, controls
        pose = state.wall_pose
        walls = [c.wall_struct(pose.walls if pose is not None else None) for c in controls]
        self.walls = wp.array(walls, dtype=Walls, device=state.device)
        """Per world: the walls the step sees."""
        anomalies = []
        for c, own in zip(controls, state.world_anomalies, strict=True):
            a = Anomalies()
            for name in ANOMALY_FIELDS:
                setattr(a, name, getattr(own, name))
            a.speed_limit = c.speed_limit
            anomalies.append(a)
        self.anomalies = wp.array(anomalies, dtype=Anomalies, device=state.device)
        """Per world: the anomaly counters, with the control's speed limit."""
        self.sensors = wp.array(state.world_sensors, dtype=Sensors, device=state.device)
        """Per world: the sensors' accumulators. (Made here, before any capture: an array
        allocated while capturing would belong to the graph.)"""
        self.graphs: dict[int, object] = {}
        """Graphs by the (even, power-of-two) number of steps each replays."""
        self.home = None
        """The position buffer the graphs were captured with."""
        self.contacts = state.contacts
        """The lists the graphs were captured with (a growth makes new ones)."""
