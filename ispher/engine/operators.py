"""SPH operators over a full CSR neighbour list (PHYSICS.md "SPH operators").

Conventions: particles ``[0, n_fluid)`` are fluid, ``[n_fluid, n_centre)`` wall
particles, ``[n_centre, N)`` dummy particles. ``r_ab = r_a - r_b`` and
``grad_a W_ab = dW/dr (r_ab) r_ab / |r_ab|``, so ``r_ab . grad_a W_ab = r dW/dr``.
Every pass loops over the neighbour list of a centre and only writes that centre's
entry (gather), so all passes are ``prange``-parallel without races.
"""
import numpy as np

from .jit import jit_parallel, prange
from .kernel import dwdr_cubic, w_cubic


@jit_parallel
def summation_density(x, mass, n_centre, offsets, indices, h, norm):
    """``rho_a = sum_b m_b W_ab`` with the self term (thesis eq. 2.18)."""
    rho = np.empty(n_centre)
    w0 = w_cubic(0.0, h, norm)
    for a in prange(n_centre):
        s = mass[a] * w0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            s += mass[b] * w_cubic(np.sqrt(dx * dx + dy * dy), h, norm)
        rho[a] = s
    return rho


@jit_parallel
def velocity_and_position_divergence(x, u, rho, mass, volume, n_centre, offsets, indices, h, norm):
    """Velocity divergence and position divergence of every centre.

    ``(div u)_a = (1/rho_a) sum_b m_b (u_b - u_a) . grad_a W_ab`` (difference form,
    consistent with thesis eq. 2.22-2.23), and the position divergence of Lee et al.
    (2008) ``(div r)_a = -sum_b V_b r_ab . grad_a W_ab``, which is ~2 in the 2D interior
    whatever the compaction (it uses the neighbours' own volumes) and about 1 on a flat
    free surface; thesis section 3.6.2 cites it as a surface criterion.
    """
    div_u = np.empty(n_centre)
    div_r = np.empty(n_centre)
    for a in prange(n_centre):
        su = 0.0
        sr = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r <= 0.0:
                continue
            f = dwdr_cubic(r, h, norm) / r  # grad_a W_ab = f * r_ab
            su += mass[b] * ((u[b, 0] - u[a, 0]) * dx + (u[b, 1] - u[a, 1]) * dy) * f
            sr -= volume[b] * (dx * dx + dy * dy) * f
        div_u[a] = su / rho[a]
        div_r[a] = sr
    return div_u, div_r


@jit_parallel
def density_and_divergence(x, u, mass, n_centre, offsets, indices, h, norm):
    """Summation density and velocity divergence in one pass (for the after-correction diagnostics)."""
    rho = np.empty(n_centre)
    div_u = np.empty(n_centre)
    w0 = w_cubic(0.0, h, norm)
    for a in prange(n_centre):
        s = mass[a] * w0
        su = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = np.sqrt(dx * dx + dy * dy)
            s += mass[b] * w_cubic(r, h, norm)
            if r > 0.0:
                f = dwdr_cubic(r, h, norm) / r
                su += mass[b] * ((u[b, 0] - u[a, 0]) * dx + (u[b, 1] - u[a, 1]) * dy) * f
        rho[a] = s
        div_u[a] = su / s
    return rho, div_u


@jit_parallel
def laminar_viscosity(x, u, rho, mass, n_fluid, n_centre, offsets, indices, h, norm, nu, eta2, no_slip):
    """Laminar viscous acceleration of the fluid particles (thesis eq. 2.34; Lo & Shao 2002, Morris et al. 1997).

    ``(nu lap u)_a = sum_b m_b 4 nu / (rho_a + rho_b) (r_ab . grad_a W_ab) / (|r_ab|^2 + eta^2) u_ab``,
    ``eta^2 = (0.1 h)^2``. Boundary particles carry their wall velocity; with
    ``no_slip`` false they are left out (free slip).
    """
    acc = np.zeros((n_fluid, 2))
    for a in prange(n_fluid):
        ax = 0.0
        ay = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_fluid and not no_slip:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            r = np.sqrt(r2)
            if r <= 0.0:
                continue
            c = mass[b] * 4.0 * nu / (rho[a] + rho[b]) * (r * dwdr_cubic(r, h, norm)) / (r2 + eta2)
            ax += c * (u[a, 0] - u[b, 0])
            ay += c * (u[a, 1] - u[b, 1])
        acc[a, 0] = ax
        acc[a, 1] = ay
    return acc


@jit_parallel
def symmetric_pressure_gradient(x, p, mass, rho0, n_fluid, offsets, indices, h, norm):
    """``(grad P / rho)_a = sum_b m_b (P_a/rho0^2 + P_b/rho0^2) grad_a W_ab`` (thesis eq. 2.26).

    rho0 replaces rho on the left of the PPE (thesis), so it does here too, keeping
    the correction consistent with the matrix that was solved. Dummy particles carry
    the pressure of their wall particle (Neumann condition, thesis 3.6.1).
    """
    g = np.zeros((n_fluid, 2))
    inv = 1.0 / (rho0 * rho0)
    for a in prange(n_fluid):
        gx = 0.0
        gy = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r <= 0.0:
                continue
            c = mass[b] * (p[a] + p[b]) * inv * dwdr_cubic(r, h, norm) / r
            gx += c * dx
            gy += c * dy
        g[a, 0] = gx
        g[a, 1] = gy
    return g


@jit_parallel
def nearest_boundary_side(x, n_fluid, n_centre, offsets, indices, wall_of, wall_normal):
    """Signed distance of every fluid particle from the wall line at its nearest boundary particle.

    ``wall_of[j - n_fluid]`` maps any boundary particle ``j`` to its wall particle,
    ``wall_normal`` (per wall particle, unit, into the fluid). A negative value means
    the particle sits behind a wall: it crossed it. ``+inf`` when no boundary
    particle is in range.
    """
    side = np.full(n_fluid, np.inf)
    for a in prange(n_fluid):
        best = np.inf
        wbest = -1
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b < n_fluid:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            d2 = dx * dx + dy * dy
            if d2 < best:
                best = d2
                wbest = wall_of[b - n_fluid]
        if wbest >= 0:
            w = wbest - n_fluid
            side[a] = (x[a, 0] - x[wbest, 0]) * wall_normal[w, 0] + (x[a, 1] - x[wbest, 1]) * wall_normal[w, 1]
    return side


@jit_parallel
def fickian_shift(x, volume, surface, n_fluid, offsets, indices, h, norm, coeff, d0, max_frac):
    """Particle shifting ``dr_a = -D grad C_a``, ``D = coeff h^2`` (Xu et al. 2009; Lind et al. 2012).

    ``grad C_a = sum_b V_b (1 + 0.2 (W_ab / W(D0))^4) grad_a W_ab`` (Lind et al. 2012
    eq. 13, the tensile term keeps pairs from clumping). Not part of the thesis: an
    option that keeps a square lattice from re-arranging along diagonals under
    pressure. Free-surface particles and particles next to them are not shifted
    (their concentration gradient is a truncation artefact, shifting would inflate
    the surface); each shift is capped at ``max_frac * D0``.
    """
    dr = np.zeros((n_fluid, 2))
    w_d0 = w_cubic(d0, h, norm)
    for a in prange(n_fluid):
        if surface[a]:
            continue
        gx = 0.0
        gy = 0.0
        near_surface = False
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b < n_fluid and surface[b]:
                near_surface = True
                break
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r <= 0.0 or r >= 2.0 * h:
                continue
            q = w_cubic(r, h, norm) / w_d0
            f = volume[b] * (1.0 + 0.2 * q * q * q * q) * dwdr_cubic(r, h, norm) / r
            gx += f * dx
            gy += f * dy
        if near_surface:
            continue
        sx = -coeff * h * h * gx
        sy = -coeff * h * h * gy
        s = np.sqrt(sx * sx + sy * sy)
        cap = max_frac * d0
        if s > cap:
            sx *= cap / s
            sy *= cap / s
        dr[a, 0] = sx
        dr[a, 1] = sy
    return dr
