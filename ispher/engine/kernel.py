"""Cubic-spline smoothing kernel (thesis eq. 2.13-2.14; Monaghan & Lattanzio 1985).

``W(r, h) = sigma_d / h^d * {1 - 1.5 q^2 + 0.75 q^3 (0 <= q < 1); 0.25 (2 - q)^3 (1 <= q < 2); 0}``,
``q = r / h``, support ``2h``; ``sigma_1 = 2/3``, ``sigma_2 = 10/(7 pi)``, ``sigma_3 = 1/pi``.
"""
import math

from .jit import jit

SIGMA = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}


def kernel_norm(h: float, dim: int = 2) -> float:
    """Normalisation ``sigma_d / h^d`` of the cubic spline."""
    return SIGMA[dim] / h**dim


@jit
def w_cubic(r, h, norm):
    """Kernel value W(r, h); ``norm`` = sigma_d / h^d (thesis eq. 2.13)."""
    q = r / h
    if q < 1.0:
        return norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    if q < 2.0:
        t = 2.0 - q
        return norm * 0.25 * t * t * t
    return 0.0


@jit
def dwdr_cubic(r, h, norm):
    """Radial derivative dW/dr (<= 0); the gradient is ``dW/dr * r_ab / |r_ab|`` (thesis eq. 2.14)."""
    q = r / h
    if q < 1.0:
        return norm / h * (-3.0 * q + 2.25 * q * q)
    if q < 2.0:
        t = 2.0 - q
        return -norm / h * 0.75 * t * t
    return 0.0
