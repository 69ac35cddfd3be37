"""Capillary liquid bridges: force laws and liquid bookkeeping.

A bridge forms when two surfaces touch (particle-particle or particle-wall), persists while
they separate and ruptures at the Lian et al. (1993) distance ``s_c = (1 + theta/2) V^(1/3)``
(theta the contact angle [rad], V the bridge volume [m^3]).

Liquid sharing (the seed double counts: each of a particle's bridges took all its liquid).
Here a particle's liquid volume L_i is split equally among the bridges it has, so a bridge
holds ``V_ij = L_i / n_i + L_j / n_j`` (a wall adds no liquid: ``V = L_i / n_i``), with n the
bridge counts of the previous step. Summed over all bridges this is exactly the liquid of
the particles that have bridges: nothing is counted twice and nothing is created. When a
bridge ruptures its liquid returns to the remaining bridges of both particles. A particle's
liquid follows the moisture of its material when it is inserted (``set_moisture`` changes it
for new material, and optionally for what is already in the scene).

Force laws, all bounded at contact (a surface separation s <= 0 takes the s = 0 value, which
is what keeps the seed's "explosive rejection" case, very high cohesion with overlap,
stable), with R = 2 R1 R2 / (R1 + R2) (R = 2 R1 for a sphere on a wall):
* Willett et al. (2000) closed form (default):
  ``F = 2 pi R gamma cos(theta) / (1 + 2.1 S + 10 S^2)``, ``S = (s/2) sqrt(R/V)``;
* Rabinovich et al. (2005):
  ``F = 2 pi R gamma cos(theta) / (1 + s/(2 d_sp)) + 2 pi R gamma sin(a) sin(theta + a)``;
* the seed's toroidal approximation (Bridgeman 2010, eqs 4.68-4.74): a meniscus circle of
  fixed radius ``R_k = (V / (2 pi^2))^(1/3)`` tangent to both spheres, neck radius
  ``y0 = h - R_k`` (h the height of the circle's centre above the line of centres) and
  ``F = 2 pi gamma y0 + pi y0^2 gamma (1/R_k - 1/y0)`` (zero contact angle).
"""

import warp as wp

CAPILLARY_NONE = 0
CAPILLARY_WILLETT = 1
CAPILLARY_RABINOVICH = 2
CAPILLARY_TOROIDAL = 3
CAPILLARY_MODELS = {
    "none": CAPILLARY_NONE,
    "willett": CAPILLARY_WILLETT,
    "rabinovich": CAPILLARY_RABINOVICH,
    "toroidal": CAPILLARY_TOROIDAL,
}

WALL_RADIUS_FACTOR = wp.constant(1.0e3)
"""A wall enters the toroidal geometry as a sphere this many particle radii large."""


def liquid_volume(mass, moisture_percent, liquid_density: float = 1000.0):
    """Liquid volume [m^3] carried by solids of ``mass`` [kg] at a wet-basis moisture [wt %]
    (liquid mass over total wet mass, as plants report it)."""
    w = moisture_percent / 100.0
    return mass * w / (1.0 - w) / liquid_density


@wp.func
def rupture_distance(volume: float, contact_angle: float):
    """Lian et al. (1993) rupture separation [m]."""
    return (1.0 + 0.5 * contact_angle) * wp.pow(volume, 1.0 / 3.0)


@wp.func
def willett_force(s: float, volume: float, r_cap: float, gamma: float, theta: float):
    sep = wp.max(s, 0.0)
    big_s = 0.5 * sep * wp.sqrt(r_cap / volume)
    return 2.0 * wp.pi * r_cap * gamma * wp.cos(theta) / (1.0 + 2.1 * big_s + 10.0 * big_s * big_s)


@wp.func
def rabinovich_force(s: float, volume: float, r_cap: float, gamma: float, theta: float):
    sep = wp.max(s, 1.0e-12 * r_cap)
    root = wp.sqrt(1.0 + 2.0 * volume / (wp.pi * r_cap * sep * sep))
    d_sp = 0.5 * sep * (-1.0 + root)
    alpha = wp.sqrt(sep / r_cap * (-1.0 + root))
    f0 = 2.0 * wp.pi * r_cap * gamma
    return f0 * wp.cos(theta) / (1.0 + sep / (2.0 * d_sp)) + f0 * wp.sin(alpha) * wp.sin(
        theta + alpha
    )


@wp.func
def toroidal_force(s: float, volume: float, r1: float, r2: float, gamma: float):
    sep = wp.max(s, 0.0)
    r_k = wp.pow(volume / (2.0 * wp.pi * wp.pi), 1.0 / 3.0)
    a = r1 + r_k
    b = r2 + r_k
    d = r1 + r2 + sep
    along = (a * a - b * b + d * d) / (2.0 * d)
    h = wp.sqrt(wp.max(a * a - along * along, 0.0))
    y0 = h - r_k
    if y0 <= 0.0:
        return float(0.0)
    return 2.0 * wp.pi * gamma * y0 + wp.pi * y0 * y0 * gamma * (1.0 / r_k - 1.0 / y0)


def make_capillary(model: int):
    """The bridge force [N] (attractive, >= 0) as a Warp function of
    ``(s, volume, r1, r2, gamma, theta)``; ``r2 <= 0`` means a wall."""

    @wp.func
    def capillary(s: float, volume: float, r1: float, r2: float, gamma: float, theta: float):
        r_cap = 2.0 * r1
        r_other = r1 * WALL_RADIUS_FACTOR
        if r2 > 0.0:
            r_cap = 2.0 * r1 * r2 / (r1 + r2)
            r_other = r2
        if wp.static(model == CAPILLARY_WILLETT):
            return willett_force(s, volume, r_cap, gamma, theta)
        elif wp.static(model == CAPILLARY_RABINOVICH):
            return rabinovich_force(s, volume, r_cap, gamma, theta)
        else:
            return toroidal_force(s, volume, r1, r_other, gamma)

    return capillary
