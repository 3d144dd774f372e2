"""Smoothing kernels: unit integral, lattice sums near 1, gradient = dW/dr / r (docs/formulation.md)."""
import math

import numpy as np
import pytest
import taichi as ti

from taichisph.driver import backend
from taichisph.sph.kernels import make_kernel


@pytest.fixture(scope="module", autouse=True)
def runtime():
    backend.init("cpu", 2, "f64")


def evaluate(kernel, r2):
    w = ti.field(ti.f64, len(r2))
    g = ti.field(ti.f64, len(r2))
    src = ti.field(ti.f64, len(r2))
    src.from_numpy(r2)

    @ti.kernel
    def run():
        for i in src:
            w[i] = kernel.w(src[i])
            g[i] = kernel.grad_factor(src[i])

    run()
    return w.to_numpy(), g.to_numpy()


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_integrates_to_one(name, dim):
    h = 0.7
    r = np.linspace(0, 2 * h, 4001)
    w, _ = evaluate(make_kernel(name, dim, h), r ** 2)
    shell = 2 * math.pi * r if dim == 2 else 4 * math.pi * r ** 2
    assert np.trapezoid(w * shell, r) == pytest.approx(1.0, abs=1e-6)
    assert w[-1] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_lattice_sum_reproduces_density(name, dim):
    """sum_b V_b W_ab over a regular lattice of spacing dp, h = sqrt(dim) dp: rho0 within 2 %."""
    dp = 0.1
    h = math.sqrt(dim) * dp
    k = np.arange(-5, 6) * dp
    pts = np.stack(np.meshgrid(*[k] * dim, indexing="ij"), -1).reshape(-1, dim)
    w, _ = evaluate(make_kernel(name, dim, h), (pts ** 2).sum(1))
    assert w.sum() * dp ** dim == pytest.approx(1.0, rel=0.02)


@pytest.mark.parametrize("name", ["wendland", "cubic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_factor_is_derivative_over_r(name, dim):
    h = 0.5
    r = np.linspace(0.01, 1.99 * h, 400)
    kernel = make_kernel(name, dim, h)
    eps = 1e-6
    w_plus, _ = evaluate(kernel, (r + eps) ** 2)
    w_minus, _ = evaluate(kernel, (r - eps) ** 2)
    _, factor = evaluate(kernel, r ** 2)
    np.testing.assert_allclose(factor * r, (w_plus - w_minus) / (2 * eps), rtol=1e-5,
                               atol=1e-6 * np.abs(factor * r).max())
