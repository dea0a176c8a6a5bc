"""Fourier operators of NASA TN D-7856 Appendix B against direct evaluation of the series."""

import numpy as np
import pytest

from h9.flap import fourier

N = 3


def _series(rng: np.random.Generator, n: int) -> np.ndarray:
    c = rng.normal(size=2 * (n + 1))
    c[n + 1] = 0.0  # b_0 multiplies sin(0)
    return c


def test_coefficients_invert_evaluate():
    rng = np.random.default_rng(1)
    c = _series(rng, N)
    assert np.allclose(fourier.coefficients(fourier.evaluate(c, fourier.azimuths(32)), N), c, atol=1e-14)


def test_coefficients_refuse_aliasing():
    with pytest.raises(ValueError):
        fourier.coefficients(np.zeros(8), 4)


def test_phase_shift():
    rng = np.random.default_rng(2)
    c, d = _series(rng, N), 0.7
    psi = fourier.azimuths(32)
    assert np.allclose(fourier.phase(d, N) @ c, fourier.coefficients(fourier.evaluate(c, psi + d), N), atol=1e-14)
    assert np.allclose(fourier.phase(0.3, N) @ fourier.phase(0.4, N), fourier.phase(0.7, N), atol=1e-14)


@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_derivative(order):
    rng = np.random.default_rng(3)
    c = _series(rng, N)
    n = np.arange(N + 1)
    psi = np.linspace(0, 2 * np.pi, 17)
    # analytic K-th derivative of cos(n psi), sin(n psi)
    a, b = c[: N + 1], c[N + 1 :]
    shift = order * np.pi / 2
    exact = sum(n[k] ** order * (a[k] * np.cos(n[k] * psi + shift) + b[k] * np.sin(n[k] * psi + shift))
                for k in range(N + 1))
    assert np.allclose(fourier.evaluate(fourier.derivative(N, order) @ c, psi), exact, atol=1e-12)


@pytest.mark.parametrize("k_harmonics", [N, 2 * N])
def test_product_is_the_truncated_product(k_harmonics):
    rng = np.random.default_rng(4)
    f, g = _series(rng, k_harmonics), _series(rng, N)
    psi = fourier.azimuths(64)
    h = fourier.coefficients(fourier.evaluate(f, psi) * fourier.evaluate(g, psi), N)
    pi = fourier.product(f, N)
    assert np.allclose((pi @ g)[: N + 1], h[: N + 1], atol=1e-13)
    assert np.allclose((pi @ g)[N + 2 :], h[N + 2 :], atol=1e-13)
    # the report's b_0 row: a_0 of f on the diagonal only
    row = np.zeros(2 * (N + 1))
    row[N + 1] = f[0]
    assert np.allclose(pi[N + 1], row)


def test_product_of_constant_is_scaling_and_operator_is_linear():
    rng = np.random.default_rng(5)
    f1, f2 = _series(rng, N), _series(rng, N)
    const = np.zeros(2 * (N + 1))
    const[0] = 2.5
    assert np.allclose(fourier.product(const, N), 2.5 * np.eye(2 * (N + 1)))
    assert np.allclose(fourier.product(f1 + 3 * f2, N), fourier.product(f1, N) + 3 * fourier.product(f2, N))
