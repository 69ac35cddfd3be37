"""The tangential spring's turn onto the tangent plane and its Coulomb cap, against numpy,
from ordinary springs down to ones so small that their squared lengths underflow float32."""

import numpy as np
import pytest
import warp as wp

from dem_twin.core.contact_laws import project_onto_plane, tangential_force

from .helpers import DEVICE


@wp.kernel(enable_backward=False)
def _project(
    spring: wp.array(dtype=wp.vec3), n: wp.array(dtype=wp.vec3), out: wp.array(dtype=wp.vec3)
):
    i = wp.tid()
    out[i] = project_onto_plane(spring[i], n[i])


@wp.kernel(enable_backward=False)
def _tangential(
    spring: wp.array(dtype=wp.vec3),
    v_t: wp.array(dtype=wp.vec3),
    n: wp.array(dtype=wp.vec3),
    k_t: float,
    c_t: float,
    f_n: float,
    mu: float,
    dt: float,
    force: wp.array(dtype=wp.vec3),
    spring_out: wp.array(dtype=wp.vec3),
):
    i = wp.tid()
    f, s = tangential_force(spring[i], v_t[i], n[i], k_t, c_t, f_n, mu, dt)
    force[i] = f
    spring_out[i] = s


def _run(kernel, inputs, outputs):
    arrays = [
        wp.array(a, dtype=wp.vec3, device=DEVICE) if isinstance(a, np.ndarray) else a
        for a in inputs
    ]
    out = [wp.zeros(len(inputs[0]), dtype=wp.vec3, device=DEVICE) for _ in range(outputs)]
    wp.launch(kernel, dim=len(inputs[0]), inputs=arrays + out, device=DEVICE)
    return [o.numpy().astype(float) for o in out]


def _unit(v):
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def test_projection_keeps_length_in_the_plane():
    rng = np.random.default_rng(3)
    n = _unit(rng.normal(size=(200, 3)))
    spring = rng.normal(size=(200, 3)) * 1e-4
    spring[:50] -= n[:50] * np.sum(spring[:50] * n[:50], axis=1, keepdims=True)  # in plane
    spring[50:100] += n[50:100] * 1e-9  # the small tilt of one step's turn
    (got,) = _run(_project, [spring.astype(np.float32), n.astype(np.float32)], 1)
    t = spring - n * np.sum(spring * n, axis=1, keepdims=True)
    want = t * (np.linalg.norm(spring, axis=1) / np.linalg.norm(t, axis=1))[:, None]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * 1e-4)
    assert np.all(np.abs(np.sum(got * n, axis=1)) < 1e-6 * np.linalg.norm(spring, axis=1))


@pytest.mark.parametrize("size", [1e-5, 1e-19, 1e-21, 1e-23])
def test_projection_of_tiny_springs_is_finite(size):
    """A spring along the normal leaves nothing in the plane, at any size (its float32
    rounding residue is not turned into a direction); near 1e-19 m its squared length is
    subnormal and the relative bound underflows to zero, and below 1e-22 m it is zero."""
    n = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, 1.0, 0.0]])
    spring = n * size
    spring[2] = [size, 0.0, 0.0]  # and one in the plane keeps its length
    (got,) = _run(_project, [spring.astype(np.float32), n.astype(np.float32)], 1)
    assert np.all(np.isfinite(got))
    assert np.all(np.linalg.norm(got, axis=1) <= size * (1 + 1e-6))
    if size > 1e-22:
        assert np.all(np.abs(got[:2]) <= 1e-6 * size)
        np.testing.assert_allclose(got[2], spring[2], rtol=1e-6)


def test_coulomb_cap():
    """Sticking contacts give the damped spring force; sliding ones are capped at mu F_n with
    the spring shortened to the cap (LIGGGHTS' tangential history)."""
    rng = np.random.default_rng(5)
    n = np.tile([0.0, 0.0, 1.0], (300, 1))
    spring = np.zeros((300, 3))
    spring[:, :2] = rng.normal(size=(300, 2)) * np.geomspace(1e-9, 1e-3, 300)[:, None]
    v_t = np.zeros((300, 3))
    v_t[:, :2] = rng.normal(size=(300, 2)) * 0.01
    k_t, c_t, f_n, mu, dt = 2.0e5, 3.0, 40.0, 0.5, 1.0e-5
    f32 = [a.astype(np.float32) for a in (spring, v_t, n)]
    force, s_out = _run(_tangential, [*f32, k_t, c_t, f_n, mu, dt], 2)
    s = spring + v_t * dt
    elastic = -k_t * s
    sliding = np.linalg.norm(elastic, axis=1) > mu * f_n
    capped = s * (mu * f_n / np.linalg.norm(elastic, axis=1))[:, None]
    damped = elastic - c_t * v_t
    scale = np.minimum(1.0, mu * f_n / np.linalg.norm(damped, axis=1))[:, None]
    want_f = np.where(sliding[:, None], -k_t * capped, damped * scale)
    want_s = np.where(sliding[:, None], capped, s)
    assert 20 < sliding.sum() < 280  # both regimes are exercised
    np.testing.assert_allclose(force, want_f, rtol=1e-5, atol=1e-5 * mu * f_n)
    np.testing.assert_allclose(s_out, want_s, rtol=1e-5, atol=1e-12)
    assert np.all(np.linalg.norm(force, axis=1) <= mu * f_n * (1 + 1e-6))
