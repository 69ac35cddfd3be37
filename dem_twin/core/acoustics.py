"""Virtual microphones: sound pressure level from the impact power on the walls.

Model (a first-order, documented approximation; the seed's "energy over distance squared" had
no acoustic units):
* each cell of the impact-energy grid radiates acoustic power ``P = eta E / T`` [W], with E
  the normal impact energy [J] it received in the window of T seconds and eta the acoustic
  efficiency (the fraction of impact energy that becomes sound, calibrated from one measured
  level, typically 1e-7 to 1e-4);
* free-field spherical spreading from the cell centre, ``I = P / (4 pi d^2)`` [W/m^2], with d
  clamped to at least ``min_distance`` (the near field is not modelled);
* cells add incoherently (intensities add); the level is
  ``L_p = 10 log10(I rho c / p_ref^2)`` dB re 20 uPa, rho c = 413 Pa s/m (air at 20 C).
Limits: no reflections, enclosure or absorption (a chute hood is reverberant: levels inside
are higher), no frequency content or A-weighting, no background noise (belt drives, motors);
the efficiency absorbs all of that at the calibration point, so predictions are most
trustworthy for changes (design A vs B, feed rate) at the same microphone.
"""

import numpy as np

P_REF = 20e-6
"""Reference sound pressure [Pa]."""
RHO_C = 413.0
"""Characteristic impedance of air at 20 C [Pa s/m]."""


def sound_levels(
    sources: np.ndarray,
    energy: np.ndarray,
    window: float,
    microphones: np.ndarray,
    efficiency: float,
    min_distance: float = 0.1,
) -> np.ndarray:
    """Sound pressure level [dB re 20 uPa] at each microphone.

    Args:
        sources: source positions (grid cell centres) [m], shape [K, 3].
        energy: impact energy per source in the window [J], shape [K].
        window: window duration [s].
        microphones: microphone positions [m], shape [M, 3].
        efficiency: acoustic efficiency eta [-].
        min_distance: near-field clamp [m].
    """
    if window <= 0 or efficiency <= 0:
        raise ValueError("window and efficiency must be positive")
    power = efficiency * np.asarray(energy, float) / window
    d = np.linalg.norm(np.asarray(microphones, float)[:, None] - np.asarray(sources)[None], axis=2)
    intensity = (power[None] / (4.0 * np.pi * np.maximum(d, min_distance) ** 2)).sum(axis=1)
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(intensity * RHO_C / P_REF**2)


def calibrate_efficiency(measured_db: float, predicted_db_at_unit_efficiency: float) -> float:
    """Acoustic efficiency that makes the prediction match one measured level (levels scale
    as 10 log10 eta)."""
    return float(10.0 ** ((measured_db - predicted_db_at_unit_efficiency) / 10.0))


def cell_centres(lower, cell_size: float, shape) -> np.ndarray:
    """Centres [m] of the grid's cells, x fastest, shape [nx*ny*nz, 3]."""
    nx, ny, nz = shape
    iz, iy, ix = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    idx = np.stack([ix.ravel(), iy.ravel(), iz.ravel()], axis=1)
    return np.asarray(lower, float) + (idx + 0.5) * cell_size
