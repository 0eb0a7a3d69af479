"""Fluid blocks on a regular square lattice of spacing D0."""
import numpy as np


def block_lattice(origin, size, spacing):
    """Particle centres filling the rectangle ``origin + [0, size]`` at ``spacing``.

    Centres sit half a spacing inside the edges, so a block whose edge lies on a
    wall line starts D0/2 from the wall (each particle owns a D0 x D0 square).
    """
    nx = max(int(round(size[0] / spacing)), 1)
    ny = max(int(round(size[1] / spacing)), 1)
    ix, iy = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x = origin[0] + (ix.ravel() + 0.5) * spacing
    y = origin[1] + (iy.ravel() + 0.5) * spacing
    return np.column_stack([x, y])


def lattice_kernel_sum(spacing, h, norm, dim=2):
    """``sum_b W(|r_b|, h)`` over an infinite square lattice (self included).

    Used to calibrate the particle mass so that a lattice at rest has exactly the
    reference density (PHYSICS.md: the lattice sum is not exactly rho0).
    """
    from ..engine.kernel import w_cubic

    n = int(np.ceil(2.0 * h / spacing)) + 1
    s = 0.0
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            s += w_cubic(float(np.hypot(i, j) * spacing), h, norm)
    return s
