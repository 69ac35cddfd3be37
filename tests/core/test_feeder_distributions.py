"""Feeders deliver their size distribution, by number and by mass, and their mass flow
(issue 23 item 6).

``Feeder.plan`` is driven directly over thousands of insertion events (an empty region: no
solver). The delivered diameters are binned in size classes and compared with the fractions the
distribution's definition gives, computed here from that definition (closed forms; the normal
CDF through ``math.erf``), not from ``SizeDistribution``:

* number fractions: Pearson's chi-square, sum (O - E)^2 / E over the classes;
* mass fractions (ratio estimators sum m [class] / sum m): the Wald chi-square of the first
  k - 1 classes with the delta-method covariance, the equivalent test for a ratio.

Both are compared with the upper-tail chi-square critical value at p = 0.001 for k - 1 degrees
of freedom (NIST/SEMATECH e-Handbook of Statistical Methods, section 1.3.6.7.4, "Critical
Values of the Chi-Square Distribution"). The mass balance is exact bookkeeping: after every event
the mass inserted plus the mass owed is the mass flow times the time paid for, and what is owed
is less than one particle's mass.
"""

import json
import math

import numpy as np
import pytest

from dem_twin.core.distributions import SizeDistribution
from dem_twin.core.feeders import Feeder, FeederSpec

CHI2_CRITICAL_P001 = {1: 10.828, 2: 13.816, 3: 16.266, 4: 18.467, 5: 20.515, 6: 22.458, 7: 24.322}
"""Upper-tail chi-square critical values at p = 0.001 by degrees of freedom (NIST/SEMATECH
e-Handbook, 1.3.6.7.4)."""
DENSITY = 2650.0
"""Particle density [kg/m^3]."""
MASS_FLOW = 2.0
"""Feed rate [kg/s]."""
EVENTS = 3000
MM = 1e-3


def _mass(d):
    return DENSITY * np.pi / 6.0 * np.asarray(d) ** 3


def _feed(sizes: SizeDistribution, events: int = EVENTS) -> tuple[np.ndarray, Feeder]:
    """Diameters [m] a feeder delivers over ``events`` events into an empty 4 x 4 x 4 lattice,
    in delivery order, and the feeder. After every event the mass balance holds and, unless
    every site was taken, less than one particle's mass is owed."""
    side = 1.05 * sizes.largest * 4.5
    box = (0,) * 3, (side,) * 3
    spec = FeederSpec("feed", 0, MASS_FLOW, *box, (0,) * 3, sizes, DENSITY, seed=7)
    feeder = Feeder(spec)
    assert len(feeder.sites) == 64
    largest = _mass(sizes.largest)
    empty, no_radii = np.zeros((0, 3)), np.zeros(0)
    out, delivered, full = [], 0.0, 0
    for _ in range(events):
        _, radii, _ = feeder.plan(feeder.next_time, MASS_FLOW, empty, no_radii)
        out.append(2.0 * radii)
        delivered += _mass(2.0 * radii).sum()
        owed = MASS_FLOW * (feeder.paid_until - spec.start)
        np.testing.assert_allclose(feeder.mass_inserted + feeder.mass_owed, owed, rtol=1e-9)
        assert feeder.mass_owed >= 0.0
        if len(radii) == len(feeder.sites):
            full += 1  # every site taken: the rest is owed to the next event
        else:
            assert feeder.mass_owed < largest  # less than one particle owed
    assert full < 0.01 * events
    np.testing.assert_allclose(delivered, feeder.mass_inserted, rtol=1e-9)
    d = np.concatenate(out)
    assert feeder.count_inserted == len(d)
    return d, feeder


def _number_chi2(d, edges, expected) -> float:
    observed = np.histogram(d, edges)[0]
    assert observed.sum() == len(d)  # every diameter inside the distribution's range
    e = len(d) * np.asarray(expected)
    return float(np.sum((observed - e) ** 2 / e))


def _mass_chi2(d, edges, expected) -> tuple[np.ndarray, float]:
    """Delivered mass fractions by class and their Wald chi-square against ``expected``."""
    m = _mass(d)
    member = np.digitize(d, edges[1:-1])[:, None] == np.arange(len(edges) - 1)[None, :]
    fraction = (m[:, None] * member).sum(axis=0) / m.sum()
    # Delta method: the influence of particle i on class a is m_i ([i in a] - R_a) / sum m.
    influence = m[:, None] * (member - fraction[None, :]) / m.sum()
    r = (fraction - np.asarray(expected))[:-1]
    cov = influence[:, :-1].T @ influence[:, :-1]
    return fraction, float(r @ np.linalg.solve(cov, r))


def _check(d, edges, number, mass) -> None:
    dof = len(edges) - 2
    np.testing.assert_allclose(sum(number), 1.0, rtol=1e-12)
    np.testing.assert_allclose(sum(mass), 1.0, rtol=1e-12)
    chi2 = _number_chi2(d, edges, number)
    fraction, chi2_mass = _mass_chi2(d, edges, mass)
    limit = CHI2_CRITICAL_P001[dof]
    print(f"n={len(d)} number chi2={chi2:.2f} mass chi2={chi2_mass:.2f} (limit {limit})")
    print(f"  mass fractions {np.round(fraction, 4)} asked {np.round(mass, 4)}")
    assert chi2 < limit, f"number fractions: chi2 {chi2:.2f} >= {limit} ({dof} dof)"
    assert chi2_mass < limit, f"mass fractions: chi2 {chi2_mass:.2f} >= {limit} ({dof} dof)"


def _normalised(x):
    x = np.asarray(x, float)
    return x / x.sum()


def test_fixed_delivers_one_size_and_the_mass_flow():
    """Every diameter is the fixed one; the count is the mass paid for over one particle's
    mass (rounded down), as the mass balance says."""
    d, feeder = _feed(SizeDistribution("fixed", mean=4 * MM), events=500)
    np.testing.assert_array_equal(d, 4 * MM)
    assert len(d) == math.floor(MASS_FLOW * feeder.paid_until / _mass(4 * MM) + 1e-9)


def test_uniform_number_and_mass_fractions():
    """Uniform by number on [2, 10] mm: each of 8 equal bins holds 1/8 of the particles and a
    mass fraction proportional to b^4 - a^4."""
    a, b = 2 * MM, 10 * MM
    d, _ = _feed(SizeDistribution("uniform", minimum=a, maximum=b))
    edges = np.linspace(a, b, 9)
    _check(d, edges, np.full(8, 1 / 8), _normalised(np.diff(edges**4)))


def _normal_moments(alpha, beta):
    """int_alpha^beta z^k phi(z) dz for k = 0..3 (phi the standard normal density)."""
    phi = [math.exp(-0.5 * z * z) / math.sqrt(2 * math.pi) for z in (alpha, beta)]
    i0 = 0.5 * (math.erf(beta / math.sqrt(2)) - math.erf(alpha / math.sqrt(2)))
    i1 = phi[0] - phi[1]
    i2 = i0 + alpha * phi[0] - beta * phi[1]
    i3 = (alpha**2 + 2) * phi[0] - (beta**2 + 2) * phi[1]
    return i0, i1, i2, i3


def test_truncated_normal_number_and_mass_fractions():
    """Normal(6 mm, 2 mm) truncated to [3, 10] mm: number fraction per 1 mm bin from the normal
    CDF, mass fraction from the partial moments of (mu + sigma z)^3 (by parts: phi' = -z phi,
    so z phi = (-phi)', z^2 phi = phi + (-z phi)', z^3 phi = (-(z^2 + 2) phi)')."""
    mu, sigma, lo, hi = 6 * MM, 2 * MM, 3 * MM, 10 * MM
    d, _ = _feed(SizeDistribution("normal", mean=mu, std=sigma, minimum=lo, maximum=hi))
    edges = np.linspace(lo, hi, 8)
    number, mass = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        i0, i1, i2, i3 = _normal_moments((a - mu) / sigma, (b - mu) / sigma)
        number.append(i0)
        mass.append(mu**3 * i0 + 3 * mu**2 * sigma * i1 + 3 * mu * sigma**2 * i2 + sigma**3 * i3)
    _check(d, edges, _normalised(number), _normalised(mass))


def _sieve_fractions(sizes, passing):
    """Half-band classes of a sieve table: the mass passing is linear in diameter between the
    table's sizes, so a class [a, b] of band i holds mass M_i (b - a) / (hi - lo) and, with
    dN/dd = (dM/dd) / (rho pi d^3 / 6), a number proportional to M_i (a^-2 - b^-2) / (hi - lo)."""
    edges, number, mass = [sizes[0]], [], []
    for lo, hi, share in zip(sizes[:-1], sizes[1:], np.diff(passing), strict=True):
        mid = 0.5 * (lo + hi)
        for a, b in ((lo, mid), (mid, hi)):
            edges.append(b)
            mass.append(share * (b - a) / (hi - lo))
            number.append(share * (a**-2 - b**-2) / (hi - lo))
    return np.array(edges), _normalised(number), _normalised(mass)


def test_sieve_number_and_mass_fractions():
    """A sieve table with bands of unequal size ratio (2, 1.5, 1.67): number and mass fractions in
    each half band."""
    sizes, passing = (3 * MM, 6 * MM, 9 * MM, 15 * MM), (0.0, 0.2, 0.5, 1.0)
    d, _ = _feed(SizeDistribution("sieve", sizes=sizes, passing=passing))
    edges, number, mass = _sieve_fractions(sizes, passing)
    _check(d, edges, number, mass)


def test_sieve_two_sizes_by_mass():
    """A 30/70 mass mix of 3 and 5 mm spheres (a sieve table with two 1 um bands): by number
    0.3 / 27 : 0.7 / 125, coarse number fraction 0.3351; coarse mass fraction 0.7."""
    width = 1e-6
    sizes = (3 * MM, 3 * MM + width, 5 * MM, 5 * MM + width)
    d, _ = _feed(SizeDistribution("sieve", sizes=sizes, passing=(0.0, 0.3, 0.3, 1.0)))
    edges = np.array([3 * MM, 4 * MM, 5 * MM + width])
    number = _normalised([0.3 / 3**3, 0.7 / 5**3])
    coarse = np.mean(d > 4 * MM)
    error = math.sqrt(number[0] * number[1] / len(d))
    print(f"coarse number fraction {coarse:.4f} +- {error:.4f} (asked {number[1]:.4f})")
    _check(d, edges, number, [0.3, 0.7])


def _plans(feeder, events):
    empty, no_radii = np.zeros((0, 3)), np.zeros(0)
    return [feeder.plan(feeder.next_time, 1.5 * MASS_FLOW, empty, no_radii) for _ in range(events)]


def test_blocked_feeder_keeps_its_queue_and_owes_the_mass():
    """With every site occupied nothing is inserted and the mass is owed; once free, the feeder
    delivers the diameters it had pending, in order, first."""
    sizes = SizeDistribution("uniform", minimum=2 * MM, maximum=10 * MM)
    spec = FeederSpec("feed", 0, MASS_FLOW, (0,) * 3, (0.05,) * 3, (0,) * 3, sizes, DENSITY)
    feeder = Feeder(spec)
    _plans(feeder, 3)
    pending = feeder.pending_diameters.copy()
    assert len(pending) >= 1
    owed = feeder.mass_owed
    _, radii, _ = feeder.plan(
        feeder.next_time, MASS_FLOW, feeder.sites, np.full(len(feeder.sites), feeder.spacing)
    )
    assert len(radii) == 0
    np.testing.assert_allclose(feeder.mass_owed, owed + MASS_FLOW * feeder.period, rtol=1e-12)
    np.testing.assert_array_equal(feeder.pending_diameters, pending)
    _, radii, _ = feeder.plan(feeder.next_time, MASS_FLOW, np.zeros((0, 3)), np.zeros(0))
    np.testing.assert_array_equal(2.0 * radii[: len(pending)], pending)


@pytest.mark.parametrize("kind", ["uniform", "sieve"])
def test_snapshot_restore_continues_bit_for_bit(kind):
    """A feeder restored from a JSON round trip of its snapshot (as a checkpoint stores it)
    plans exactly what the original plans next, pending diameters included."""
    if kind == "uniform":
        sizes = SizeDistribution("uniform", minimum=2 * MM, maximum=10 * MM)
    else:
        sizes = SizeDistribution("sieve", sizes=(2 * MM, 4 * MM, 9 * MM), passing=(0, 0.4, 1))
    spec = FeederSpec("feed", 0, MASS_FLOW, (0,) * 3, (0.05,) * 3, (0,) * 3, sizes, DENSITY)
    original = Feeder(spec)
    _plans(original, 20)
    copy = Feeder(spec)
    copy.restore(json.loads(json.dumps(original.snapshot())))
    for a, b in zip(_plans(original, 20), _plans(copy, 20), strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)
    assert json.dumps(original.snapshot()) == json.dumps(copy.snapshot())


def test_zero_mass_flow_inserts_nothing_and_a_later_rate_feeds():
    """A feeder whose scene asks for 0 kg/s owes nothing (no mass, not NaN: a NaN once filled
    the whole lattice), but keeps looking: a rate set later is fed from the next look on, and
    the mass owed over the events that follow is the rate times their span."""
    sizes = SizeDistribution("fixed", mean=4 * MM)
    feeder = Feeder(FeederSpec("feed", 0, 0.0, (0,) * 3, (0.05,) * 3, (0,) * 3, sizes, DENSITY))
    _, radii, _ = feeder.plan(0.0, 0.0, np.zeros((0, 3)), np.zeros(0))
    assert len(radii) == 0 and feeder.mass_owed == 0.0
    assert feeder.due(1.0)
    start = feeder.next_time
    t = start
    for _ in range(10):  # the rate now in force: the events come at its period
        feeder.plan(t, MASS_FLOW, np.zeros((0, 3)), np.zeros(0))
        t = feeder.next_time
    delivered = feeder.mass_inserted + feeder.mass_owed
    np.testing.assert_allclose(delivered, MASS_FLOW * (t - start), rtol=1e-12)
