"""The ghost free-surface model's per-particle terms, compiled (:meth:`ispher.step.ISPHStep._surface_model`).

A centre with Shepard sum ``S < 1`` near a flagged surface is taken to sit at the distance ``d``
inside a flat surface with that ``S`` (the half-plane tables of :func:`ispher.step.half_plane_tables`);
the support beyond is filled with ghosts whose pressure falls linearly to 0 on the surface line
(Shao & Lo's Laplacian gains a diagonal term, the corrected gradient two ghost moments). This module
evaluates those table look-ups and tapers for every centre in one compiled parallel loop, with the arithmetic
of the numpy expressions it replaces, so the results are the same bit for bit (the tests compare).
"""
import numpy as np

from .jit import jit, jit_parallel, prange


@jit
def interp(x, xp, fp):
    """``numpy.interp(x, xp, fp)`` for one value, by numpy's own rule (``xp`` non-decreasing): ``fp[0]``
    below ``xp[0]``, ``fp[-1]`` from ``xp[-1]`` on, ``fp[j]`` where ``x == xp[j]``, else the line through
    ``(xp[j], fp[j])`` and ``(xp[j + 1], fp[j + 1])`` with ``j`` the last index where ``xp[j] <= x``."""
    n = xp.shape[0]
    if x < xp[0]:
        return fp[0]
    if x >= xp[n - 1]:
        return fp[n - 1]
    lo = 0
    hi = n - 1  # xp[lo] <= x < xp[hi]
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    if xp[lo] == x:
        return fp[lo]
    slope = (fp[lo + 1] - fp[lo]) / (xp[lo + 1] - xp[lo])
    return slope * (x - xp[lo]) + fp[lo]


@jit_parallel
def ghost_terms(S, gs, near, skip, spray, volume, n_fluid, tab_s, tab_d, tab_a1, tab_b, tab_bt, d_min, s0, s1):
    """For every centre (``S``, ``near``, ``spray`` per centre; ``skip`` per particle; ``gs`` = grad S):
    the outward normal ``-grad S/|grad S|``, the depth ``d(S)``, the Dirichlet flags (``S <= 1/2``,
    ``d <= d_min`` or spray, and not dry), the ghost diagonal ``extra_diag`` and, for the fluid centres,
    the ghost gradient moments ``t_ghost`` (xx, xy, yy) and ``r_ghost``, tapered by ``z^2 (3 - 2z)``,
    ``z = clip((s1 - S)/(s1 - s0), 0, 1)``."""
    nc = S.shape[0]
    nrm = np.empty((nc, 2))
    d = np.empty(nc)
    dirichlet = np.empty(nc, np.bool_)
    extra_diag = np.zeros(nc)
    t_ghost = np.zeros((n_fluid, 3))
    r_ghost = np.zeros((n_fluid, 2))
    span = s1 - s0
    for a in prange(nc):
        gx = gs[a, 0]
        gy = gs[a, 1]
        m = max(np.sqrt(gx * gx + gy * gy), 1e-300)
        nx = -gx / m
        ny = -gy / m
        nrm[a, 0] = nx
        nrm[a, 1] = ny
        da = interp(S[a], tab_s, tab_d)
        d[a] = da
        dry = skip[a]
        di = ((S[a] <= 0.5) or (da <= d_min) or spray[a]) and not dry
        dirichlet[a] = di
        z = min(max((s1 - S[a]) / span, 0.0), 1.0)
        taper = z * z * (3.0 - 2.0 * z)
        if not (near[a] and not di and not dry and taper > 0.0):
            continue
        extra_diag[a] = taper * volume[a] * interp(da, tab_d, tab_a1) / da
        if a >= n_fluid:
            continue
        bn = interp(da, tab_d, tab_b) * taper
        bt = interp(da, tab_d, tab_bt) * taper
        t_ghost[a, 0] = -(bn * nx * nx + bt * ny * ny)
        t_ghost[a, 1] = -(bn - bt) * nx * ny
        t_ghost[a, 2] = -(bn * ny * ny + bt * nx * nx)
        f = bn / da
        r_ghost[a, 0] = f * nx
        r_ghost[a, 1] = f * ny
    return nrm, d, dirichlet, extra_diag, t_ghost, r_ghost
