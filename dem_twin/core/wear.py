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


def triangle_wear(channels: dict, areas: np.ndarray, window: float, coefficients: dict) -> dict:
    """Wear depth rates [mm/year] per triangle (``wear_depth_rate``) from sensor channels
    accumulated over ``window`` seconds (``tri_shear_work`` and ``tri_erosion``; the first
    ``len(areas)`` entries are the triangles) with the ``coefficients`` of each triangle."""
    count = len(areas)
    return wear_depth_rate(
        channels["tri_shear_work"][:count],
        channels["tri_erosion"][:count],
        areas,
        window,
        coefficients["archard"],
        coefficients["finnie"],
        coefficients["hardness"],
    )


def coefficients(materials) -> dict[str, np.ndarray]:
    """Archard and Finnie coefficients [-] and hardness [Pa] of each of ``materials``."""
    return {
        "archard": np.array([m.archard_coefficient for m in materials], float),
        "finnie": np.array([m.finnie_coefficient for m in materials], float),
        "hardness": np.array([m.hardness for m in materials], float),
    }


def patch_map(
    area: np.ndarray,
    window: dict,
    cumulative: dict,
    window_s: float,
    run_s: float,
    coeffs: dict[str, np.ndarray],
) -> dict[str, np.ndarray]:
    """The wear map per surface patch (``patches.py``) from the patch channels of a sensor
    window and of the cumulative totals: impact power [W/m^2] in the window, impact energy
    [J/m^2] and impacts since the start, and the wear depth rates [mm/year] (Archard, Finnie
    and their sum) over the ``run_s`` seconds the totals cover, and their sum over the window
    alone (``wear_rate_window``)."""
    count = len(area)
    area = np.asarray(area, float)

    def rates_over(channels: dict, span: float) -> dict[str, np.ndarray]:
        return wear_depth_rate(
            channels["patch_shear_work"][:count],
            channels["patch_erosion"][:count],
            np.maximum(area, 1e-300),
            span,
            coeffs["archard"],
            coeffs["finnie"],
            coeffs["hardness"],
        )

    rates, now = rates_over(cumulative, run_s), rates_over(window, window_s)
    return {
        "impact_power_per_m2": window["patch_impact_energy"][:count] / area / window_s,
        "impact_energy_per_m2": cumulative["patch_impact_energy"][:count] / area,
        "impacts": cumulative["patch_impact_count"][:count].copy(),
        "wear_archard": rates["archard"],
        "wear_finnie": rates["finnie"],
        "wear_rate": rates["archard"] + rates["finnie"],
        "wear_rate_window": now["archard"] + now["finnie"],
    }
