"""Damping that delivers a requested coefficient of restitution.

The textbook damping ratio ``beta = -ln(e) / sqrt(ln(e)^2 + pi^2)`` is exact only for a linear
spring-dashpot that is allowed to pull the spheres together at the end of the contact. A DEM
normal force is clamped at ``F_n >= 0`` (contacts do not attract), which ends the contact early
and delivers a larger restitution than asked for, and for Hertz contact the textbook ratio is
not exact even without the clamp (Thornton et al. 2013, Powder Technology 233:30).

Both contact laws used here are scale invariant: in dimensionless form the delivered
restitution depends on the damping coefficient alone, not on mass, stiffness or impact speed.
So the map ``damping -> delivered e`` is integrated once, in float64 with a fine RK4 step, and
inverted by interpolation. Dimensionless laws (overlap x, time t, unit mass, unit impact speed):

* Hertz:  x'' = -x^(3/2) - 2 beta sqrt(3/2) x^(1/4) x'   (i.e. F_d = 2 beta sqrt(m* S_n) v_n,
  S_n = 2 E* sqrt(R* delta), the form for which Thornton's fit of beta(e) holds)
* linear: x'' = -x - 2 zeta x'                          (F_d = 2 zeta sqrt(m* k_n) v_n)

with the total force clamped at zero from above (no attraction).
"""

from functools import lru_cache

import numpy as np

_GRID_SIZE = 400


def _delivered(model: str, damping: np.ndarray) -> np.ndarray:
    """Delivered restitution for an array of damping coefficients, clamp F_n >= 0."""
    damping = np.asarray(damping, dtype=np.float64)
    x = np.zeros_like(damping)
    v = np.ones_like(damping)
    e = np.full_like(damping, np.nan)
    active = np.ones(damping.shape, dtype=bool)
    # Undamped contact durations: Hertz 3.218 (dimensionless), linear pi; 4000 steps each.
    dt = 3.3 / 4000.0 if model == "hertz" else np.pi / 4000.0

    def accel(x, v):
        xp = np.maximum(x, 0.0)
        if model == "hertz":
            f = -(xp**1.5) - 2.0 * damping * np.sqrt(1.5) * xp**0.25 * v
        else:
            f = -xp - 2.0 * damping * v
        return np.minimum(f, 0.0)

    for _ in range(200000):
        k1x, k1v = v, accel(x, v)
        k2x, k2v = v + 0.5 * dt * k1v, accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v)
        k3x, k3v = v + 0.5 * dt * k2v, accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v)
        k4x, k4v = v + dt * k3v, accel(x + dt * k3x, v + dt * k3v)
        x_new = x + dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v_new = v + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        # Contact ends when the overlap returns to zero or the spheres stop approaching with no
        # force left (the clamp then holds them at zero relative speed: e is the speed there).
        ended = active & ((x_new <= 0.0) | ((accel(x_new, v_new) == 0.0) & (v_new <= 0.0)))
        e[ended] = -v_new[ended]
        active &= ~ended
        x, v = x_new, v_new
        if not active.any():
            break
    return np.clip(e, 0.0, 1.0)


@lru_cache(maxsize=2)
def _table(model: str) -> tuple[np.ndarray, np.ndarray]:
    # Damping on a grid dense near zero (e near 1 is the sensitive end).
    damping = np.concatenate([[0.0], np.geomspace(1e-4, 20.0, _GRID_SIZE - 1)])
    return damping, _delivered(model, damping)


def delivered_restitution(model: str, damping: float) -> float:
    """Restitution a contact law with clamp F_n >= 0 delivers for a damping coefficient.

    Args:
        model: ``"hertz"`` or ``"linear"``.
        damping: Hertz ``beta`` or linear damping ratio ``zeta`` (dimensionless).
    """
    return float(_delivered(_check_model(model), np.array([damping]))[0])


def damping_for_restitution(model: str, restitution: float) -> float:
    """Damping coefficient (Hertz ``beta`` or linear ``zeta``) that delivers ``restitution``.

    Args:
        model: ``"hertz"`` or ``"linear"``.
        restitution: requested normal coefficient of restitution, 0 < e <= 1.
    """
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution must be in (0, 1], got {restitution}")
    damping, e = _table(_check_model(model))
    if restitution >= 1.0:
        return 0.0
    # e decreases monotonically with damping; np.interp needs increasing x.
    return float(np.interp(restitution, e[::-1], damping[::-1]))


def _check_model(model: str) -> str:
    if model not in ("hertz", "linear"):
        raise ValueError(f"contact model must be 'hertz' or 'linear', got {model!r}")
    return model
