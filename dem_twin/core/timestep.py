"""Time-step limits from the stiffest contact.

Three figures per contact pair of the scene, evaluated for the smallest particles:

* the contact duration ``t_c`` at the characteristic impact speed V (Hertz:
  ``t_c = 2.868 (m*^2 / (R* E*^2 V))^(1/5)``; linear: ``pi / omega_0``, undamped), which sets the
  recommended step ``dt = factor * t_c`` (about 1/factor steps resolve each impact);
* the Rayleigh time ``t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)`` (reported);
* the stability limit of the symplectic Euler integrator for the stiffest oscillator of the
  contact, ``dt_crit = 2 / omega (sqrt(1 + zeta^2) - zeta)``, with ``omega`` the larger of the
  normal mode ``sqrt(k_n / m*)`` and the tangential mode ``sqrt(7 k_t / (2 m*))`` (sliding with
  rolling couples a sphere's spin: its effective mass is 2/7 m*), Hertz stiffness taken at the
  maximum overlap of an impact at V. A requested step above ``dt_crit`` is refused.
"""

from dataclasses import dataclass

import numpy as np

from .materials import PairTable


class UnstableTimeStepError(ValueError):
    """A requested time step exceeds the integrator's stability limit."""


@dataclass(frozen=True)
class TimeStepReport:
    contact_time: float
    """Shortest contact duration at the characteristic speed [s]."""
    rayleigh_time: float
    """Shortest Rayleigh time of the particle materials [s]."""
    stable_limit: float
    """Largest stable time step [s]."""
    recommended: float
    """factor x contact_time, capped below the stable limit [s]."""
    limiting_pair: str
    """Which contact sets the limit (material names and radius)."""
    capped: bool = False
    """The recommended step is the stability cap, shorter than factor x contact_time."""


def _pair_limits(normal_model, e_star, g_star, damping, r_eff, m_eff, v):
    if normal_model == "hertz":
        t_c = 2.868 * (m_eff**2 / (r_eff * e_star**2 * v)) ** 0.2
        delta = (15.0 * m_eff * v**2 / (16.0 * e_star * np.sqrt(r_eff))) ** 0.4
        k_n = 2.0 * e_star * np.sqrt(r_eff * delta)
        k_t = 8.0 * g_star * np.sqrt(r_eff * delta)
    else:
        a = np.sqrt(r_eff) * e_star
        k_n = 16.0 / 15.0 * a * (15.0 * m_eff * v**2 / (16.0 * a)) ** 0.2
        k_t = 2.0 / 7.0 * k_n
        # Undamped duration: heavy (even over-critical) damping must not lengthen the step.
        t_c = np.pi / np.sqrt(k_n / m_eff)
    omega = max(np.sqrt(k_n / m_eff), np.sqrt(3.5 * k_t / m_eff))
    stable = 2.0 / omega * (np.sqrt(1.0 + damping**2) - damping)
    return t_c, stable


def time_step_limits(
    pairs: PairTable,
    normal_model: str,
    materials_in_use: dict[int, tuple[float, float]],
    wall_materials: set[int],
    densities: np.ndarray,
    poisson: np.ndarray,
    shear_moduli: np.ndarray,
    characteristic_velocity: float,
    factor: float,
) -> TimeStepReport:
    """Time-step figures for the contacts a scene can have.

    Args:
        pairs: the scene's pair table.
        normal_model: "hertz" or "linear".
        materials_in_use: particle material index -> (min radius, max radius) [m].
        wall_materials: material indices of the walls.
        densities, poisson, shear_moduli: per material [kg/m^3], [-], [Pa].
        characteristic_velocity: impact speed V [m/s].
        factor: recommended step as a fraction of the contact time.
    """
    n = pairs.count
    best = (np.inf, np.inf, "")
    t_rayleigh = np.inf
    v = characteristic_velocity
    for a, (r_a, _) in materials_in_use.items():
        t_rayleigh = min(
            t_rayleigh,
            np.pi * r_a * np.sqrt(densities[a] / shear_moduli[a]) / (0.1631 * poisson[a] + 0.8766),
        )
        m_a = 4.0 / 3.0 * np.pi * r_a**3 * densities[a]
        partners = [(b, r_b, False) for b, (r_b, _) in materials_in_use.items()]
        partners += [(w, None, True) for w in wall_materials]
        for b, r_b, is_wall in partners:
            k = a * n + b
            if is_wall:
                r_eff, m_eff = r_a, m_a
            else:
                m_b = 4.0 / 3.0 * np.pi * r_b**3 * densities[b]
                r_eff, m_eff = r_a * r_b / (r_a + r_b), m_a * m_b / (m_a + m_b)
            t_c, stable = _pair_limits(
                normal_model,
                pairs.effective_youngs_modulus[k],
                pairs.effective_shear_modulus[k],
                pairs.damping[k],
                r_eff,
                m_eff,
                v,
            )
            what = f"{pairs.names[a]}-{pairs.names[b]}{' wall' if is_wall else ''} at r={r_a:g} m"
            if stable < best[1]:
                best = (min(best[0], t_c), stable, what)
            else:
                best = (min(best[0], t_c), best[1], best[2])
    t_c, stable, what = best
    capped = 0.9 * stable < factor * t_c
    recommended = 0.9 * stable if capped else factor * t_c
    return TimeStepReport(t_c, t_rayleigh, stable, recommended, what, capped)


def check_time_step(dt: float, report: TimeStepReport) -> None:
    """Refuse a step above the stability limit, saying why and what would be stable."""
    if not (np.isfinite(dt) and dt > 0.0):
        raise UnstableTimeStepError(f"time step must be a positive number of seconds, got {dt}")
    if dt > report.stable_limit:
        raise UnstableTimeStepError(
            f"time step {dt:.3e} s is above the stability limit {report.stable_limit:.3e} s of "
            f"the stiffest contact ({report.limiting_pair}); use dt <= "
            f"{report.stable_limit:.3e} s (recommended {report.recommended:.3e} s, "
            f"contact time {report.contact_time:.3e} s)"
        )
