"""Pressure averaging over the porous interface zone (thesis 6.4).

After the PPE solve each particle of the interface zone (width 4 D0 centred on the
porous boundary) takes the cubic-spline kernel average of the pressures of its
interface-zone neighbours, itself included (thesis 6.4, after the transition zone of
Ren et al. 2014, which averaged velocities instead):

- ``kernel`` (the thesis): ``P_a <- sum_b P_b W_ab V_b / sum_b W_ab V_b`` (Shepard).
  Zeroth order: where the zone's neighbours sit on one side of a particle (the zone's
  edges, walls) it shifts a hydrostatic pressure by about ``rho g h / 2`` and drives a
  flow in water at rest (measured: 0.029 m/s after 1 s over a porous bed, alpha = 0).
- ``linear`` (a departure): the value at ``x_a`` of the kernel-weighted least-squares plane
  through the same neighbours (moving least squares of first order, Dilts 1999). It still
  smooths the noise and the kink of P across the interface but reproduces a linear
  (hydrostatic) field exactly; where the neighbours are too few or collinear it falls back
  to the Shepard average.
"""
import numpy as np

from ..engine.jit import jit_parallel, prange
from ..engine.kernel import w_cubic

SHEPARD, LINEAR = 0, 1


@jit_parallel
def interface_average(x, p, volume, zone, fixed, n_centre, offsets, indices, h, norm, order=SHEPARD):
    """The averaged pressures of the centres (fluid and wall particles) in ``zone``; the
    ``fixed`` ones (Dirichlet free-surface particles, P = 0) keep theirs but count as
    neighbours. Leave dry walls out of ``zone`` (they carry no pressure). ``order``:
    SHEPARD (thesis) or LINEAR (see the module docstring). Returns a new array of length n_centre."""
    out = p[:n_centre].copy()
    w0 = w_cubic(0.0, h, norm)
    for a in prange(n_centre):
        if not zone[a] or fixed[a]:
            continue
        # weighted sums for the plane P(x) = c0 + c . (x - x_a): moments of 1, dx, dy
        s0 = w0 * volume[a]
        sx = 0.0
        sy = 0.0
        sxx = 0.0
        sxy = 0.0
        syy = 0.0
        f0 = s0 * p[a]
        fx = 0.0
        fy = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_centre or b == a or not zone[b]:
                continue
            dx = x[b, 0] - x[a, 0]
            dy = x[b, 1] - x[a, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r >= 2.0 * h:
                continue
            w = w_cubic(r, h, norm) * volume[b]
            s0 += w
            sx += w * dx
            sy += w * dy
            sxx += w * dx * dx
            sxy += w * dx * dy
            syy += w * dy * dy
            f0 += w * p[b]
            fx += w * p[b] * dx
            fy += w * p[b] * dy
        shepard = f0 / s0
        if order == LINEAR:
            # normal equations [[s0, sx, sy], [sx, sxx, sxy], [sy, sxy, syy]] c = [f0, fx, fy]; c0 by Cramer
            det = s0 * (sxx * syy - sxy * sxy) - sx * (sx * syy - sxy * sy) + sy * (sx * sxy - sxx * sy)
            scale = s0 * (sxx * syy)
            if scale > 0.0 and det > 1e-3 * scale:
                num = f0 * (sxx * syy - sxy * sxy) - sx * (fx * syy - sxy * fy) + sy * (fx * sxy - sxx * fy)
                out[a] = num / det
                continue
        out[a] = shepard
    return out
