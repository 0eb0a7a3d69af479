"""Cubic spline: normalisation, gradient, support (thesis eq. 2.13-2.14)."""
import numpy as np
import pytest

from ispher.engine.kernel import dwdr_cubic, kernel_norm, w_cubic


@pytest.mark.parametrize("h", [0.01, 0.013, 1.0])
def test_kernel_integrates_to_one_in_2d(h):
    norm = kernel_norm(h)
    r = np.linspace(0.0, 2.0 * h, 20001)
    w = np.array([w_cubic(x, h, norm) for x in r])
    integral = np.trapezoid(w * 2.0 * np.pi * r, r)
    assert integral == pytest.approx(1.0, abs=1e-6)


def test_kernel_support_and_continuity():
    h = 0.5
    norm = kernel_norm(h)
    assert w_cubic(2.0 * h, h, norm) == 0.0 and dwdr_cubic(2.0 * h, h, norm) == 0.0
    assert w_cubic(h - 1e-12, h, norm) == pytest.approx(w_cubic(h + 1e-12, h, norm), rel=1e-9)
    assert dwdr_cubic(h - 1e-12, h, norm) == pytest.approx(dwdr_cubic(h + 1e-12, h, norm), rel=1e-6)


def test_gradient_matches_finite_difference():
    h = 0.013
    norm = kernel_norm(h)
    for r in np.linspace(0.001, 0.0259, 40):
        eps = 1e-8
        fd = (w_cubic(r + eps, h, norm) - w_cubic(r - eps, h, norm)) / (2 * eps)
        assert dwdr_cubic(r, h, norm) == pytest.approx(fd, rel=1e-5, abs=1e-3)
        assert dwdr_cubic(r, h, norm) <= 0.0
