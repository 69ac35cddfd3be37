"""Wall wear from the per-triangle channels of the impact sensors.

* Archard (sliding/abrasive wear): worn volume ``V = k W / H``, with W the frictional shear
  work dissipated on the triangle [J], H the liner's hardness [Pa] and k the dimensionless
  wear coefficient (1e-6 to 1e-3 for steels under bulk solids).
* Finnie (impact erosion, ductile): ``V = K E_f / H``, with E_f the sum of
  ``1/2 m |v|^2 f(alpha)`` over the triangle's impacts [J] (f the Finnie angle function, in
  sensors.py) and K a dimensionless erosion coefficient.
The worn depth rate is V / (triangle area x window duration), reported in mm per year of
operation at the simulated throughput (8760 h).
"""

import numpy as np

SECONDS_PER_YEAR = 8760.0 * 3600.0


def triangle_areas(triangles: np.ndarray) -> np.ndarray:
    """Areas [m^2] of triangles [T, 3, 3] [m]."""
    t = np.asarray(triangles, float)
    return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)


def wear_depth_rate(
    shear_work: np.ndarray,
    erosion_sum: np.ndarray,
    areas: np.ndarray,
    window: float,
    archard: np.ndarray,
    finnie: np.ndarray,
    hardness: np.ndarray,
) -> dict[str, np.ndarray]:
    """Wear depth rates [mm/year] per triangle.

    Args:
        shear_work: frictional work per triangle in the window [J].
        erosion_sum: Finnie sum per triangle in the window [J].
        areas: triangle areas [m^2].
        window: window duration [s].
        archard, finnie, hardness: per-triangle coefficients [-], [-] and hardness [Pa]
            (from each triangle's wall material; zero hardness means no wear model).
    """
    if window <= 0:
        raise ValueError("window must be positive")
    hard = np.asarray(hardness, float)
    safe = np.where(hard > 0, hard, 1.0)
    scale = np.where(hard > 0, 1.0, 0.0) / (np.asarray(areas, float) * window) * 1e3
    per_year = SECONDS_PER_YEAR * scale
    return {
        "archard": np.asarray(archard) * np.asarray(shear_work) / safe * per_year,
        "finnie": np.asarray(finnie) * np.asarray(erosion_sum) / safe * per_year,
    }
