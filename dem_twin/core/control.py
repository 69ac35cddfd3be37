"""The live inputs of a run: belt speeds, wall motion, moisture and feed rates.

A ``Control`` is what the plant sets while the twin runs. The solver reads its device arrays
(belt surface speeds, wall velocities and spins, the speed limit the anomaly checks use) in
place of the model's initial values; the twin reads its host values (moisture per material,
mass flow per feeder) when it inserts material. Its arrays keep their addresses when set, so
graphs captured with a control see each new value.
"""

import math

import numpy as np
import warp as wp

from .model import Model


class Control:
    """Live inputs for runs of ``model``, starting at the model's own values.

    Args:
        model: the model whose walls it drives.
        moisture: initial moisture per material [wt %, wet basis].
        feed_rate: initial mass flow per feeder name [kg/s].
    """

    def __init__(self, model: Model, moisture=(), feed_rate: dict | None = None):
        bodies = model.spec.walls
        self.model = model
        self.belt_speeds = np.array([b.belt_speed for b in bodies] or [0.0], dtype=np.float64)
        """Belt surface speed per wall body [m/s] (host copy)."""
        self.velocities = np.array([b.velocity for b in bodies] or [(0.0,) * 3], dtype=float)
        """Linear velocity per wall body [m/s] (host copy)."""
        self.angular_velocities = np.array(
            [b.angular_velocity for b in bodies] or [(0.0,) * 3], dtype=float
        )
        """Angular velocity per wall body [rad/s] (host copy)."""
        self.moisture = np.asarray(moisture, dtype=float).copy()
        """Moisture per material [wt %]: material inserted from now on carries it."""
        self.feed_rate = dict(feed_rate or {})
        """Mass flow per feeder name [kg/s]."""
        d = model.device
        self.belt_speed = wp.array(self.belt_speeds.astype(np.float32), dtype=float, device=d)
        self.velocity = wp.array(self.velocities.astype(np.float32), dtype=wp.vec3, device=d)
        self.angular_velocity = wp.array(
            self.angular_velocities.astype(np.float32), dtype=wp.vec3, device=d
        )
        self.speed_limit = wp.full(1, math.inf, dtype=float, device=d)
        """Fastest a particle can move in the scene [m/s] (``core.anomalies``; inf: no
        check), shape [1]."""

    def set_belt_speed(self, wall: int, speed: float) -> None:
        """Set a belt's surface speed [m/s] (negative runs it backwards)."""
        if not math.isfinite(speed):
            raise ValueError(f"belt speed must be finite, got {speed}")
        self.belt_speeds[wall] = float(speed)
        self.belt_speed.assign(self.belt_speeds.astype(np.float32))

    def set_angular_velocity(self, wall: int, angular_velocity) -> None:
        """Set a wall body's angular velocity [rad/s] (roll feeder rpm, pulley speed)."""
        value = np.asarray(angular_velocity, dtype=float).reshape(3)
        if not np.all(np.isfinite(value)):
            raise ValueError(f"angular velocity must be finite, got {value.tolist()}")
        self.angular_velocities[wall] = value
        self.angular_velocity.assign(self.angular_velocities.astype(np.float32))

    def set_speed_limit(self, speed: float) -> None:
        """Set the fastest a particle can move [m/s] (inf: no check)."""
        self.speed_limit.fill_(float(speed))

    def wall_struct(self, base=None):
        """The walls a step sees: ``base`` (a ``types.Walls``; default the model's) with this
        control's belt speeds and wall motion."""
        walls = self.model.wall_struct() if base is None else base
        walls.belt_speed = self.belt_speed
        walls.velocity = self.velocity
        walls.angular_velocity = self.angular_velocity
        return walls

    def snapshot(self) -> dict:
        """The host values, for a checkpoint."""
        return {
            "belt_speeds": self.belt_speeds.tolist(),
            "velocities": self.velocities.tolist(),
            "angular_velocities": self.angular_velocities.tolist(),
            "moisture": self.moisture.tolist(),
            "feed_rate": dict(self.feed_rate),
            "speed_limit": float(self.speed_limit.numpy()[0]),
        }

    def restore(self, values: dict) -> None:
        """Set the values of a ``snapshot``."""
        self.belt_speeds[:] = values["belt_speeds"]
        self.velocities[:] = values["velocities"]
        self.angular_velocities[:] = values["angular_velocities"]
        self.moisture = np.asarray(values["moisture"], dtype=float)
        self.feed_rate = dict(values["feed_rate"])
        self.belt_speed.assign(self.belt_speeds.astype(np.float32))
        self.velocity.assign(self.velocities.astype(np.float32))
        self.angular_velocity.assign(self.angular_velocities.astype(np.float32))
        self.set_speed_limit(values["speed_limit"])
