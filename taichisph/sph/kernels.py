"""Smoothing kernels W(r, h) with support 2h, as Taichi functions of r^2 (docs/formulation.md).

Each kernel gives `w(r2)` and `grad_factor(r2)`, the factor F with grad_a W_ab = F * r_ab: folding
1/|r| into the derivative keeps the pair loop free of a square root where it is not needed and of a
division by zero at r = 0, and its constants are folded once per kernel (the pair loop is most of a
step's time).
"""
import math

import taichi as ti


@ti.data_oriented
class Wendland:
    """Wendland C2: W = aD (1 - q/2)^4 (2q + 1), aD = 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D
    (Wendland 1995; the DualSPHysics default)."""

    def __init__(self, dim, h):
        self.h = h
        self.a_d = 7.0 / (4.0 * math.pi * h * h) if dim == 2 else 21.0 / (16.0 * math.pi * h ** 3)
        self.grad_c = -5.0 * self.a_d / (h * h)  # dW/dr / r = -5 aD/h^2 (1 - q/2)^3
        self.inv_h = 1.0 / h

    @ti.func
    def w(self, r2):
        q = ti.sqrt(r2) * self.inv_h
        t = ti.max(1.0 - 0.5 * q, 0.0)
        return self.a_d * t * t * t * t * (2.0 * q + 1.0)

    @ti.func
    def grad_factor(self, r2):
        q = ti.sqrt(r2) * self.inv_h
        t = ti.max(1.0 - 0.5 * q, 0.0)
        return self.grad_c * t * t * t


@ti.data_oriented
class CubicSpline:
    """Cubic B-spline (Monaghan & Lattanzio 1985): W = aD (1 - 1.5 q^2 + 0.75 q^3) for q < 1,
    aD/4 (2 - q)^3 for 1 <= q < 2; aD = 10/(7 pi h^2) in 2D, 1/(pi h^3) in 3D."""

    def __init__(self, dim, h):
        self.h = h
        self.a_d = 10.0 / (7.0 * math.pi * h * h) if dim == 2 else 1.0 / (math.pi * h ** 3)
        self.inv_h = 1.0 / h

    @ti.func
    def w(self, r2):
        q = ti.sqrt(r2) * self.inv_h
        value = 0.0
        if q < 1.0:
            value = self.a_d * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        elif q < 2.0:
            t = 2.0 - q
            value = 0.25 * self.a_d * t * t * t
        return value

    @ti.func
    def grad_factor(self, r2):
        q = ti.sqrt(r2) * self.inv_h
        value = 0.0
        if q < 1.0:
            value = self.a_d * (-3.0 + 2.25 * q) * self.inv_h * self.inv_h
        elif q < 2.0:
            t = 2.0 - q
            value = -0.75 * self.a_d * t * t * self.inv_h * self.inv_h / q
        return value


KERNELS = {"wendland": Wendland, "cubic": CubicSpline}


def make_kernel(name, dim, h):
    return KERNELS[name](dim, h)
