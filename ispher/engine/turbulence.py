"""Sub-particle-scale (SPS) turbulence: Smagorinsky eddy viscosity and the SPS stress divergence.

Thesis 3.7 (eq. 3.29-3.33), after Gotoh, Shibahara & Sakai (2001) and Lo & Shao (2002)
(PHYSICS.md "Turbulence, SPS"):

* strain rate (3.32) ``S_ij = (du_i/dx_j + du_j/dx_i) / 2`` from an SPH velocity gradient
  (3.33), ``|S| = sqrt(2 S_ij S_ij)`` (3.31);
* eddy viscosity (3.30) ``nu_T = (C_s X)^2 |S|``, X the mixing length (= D0 in the thesis),
  ``C_s = 0.12`` (Lo & Shao 2002);
* SPS stress over density (3.29) ``T_ij = tau_ij / rho = 2 nu_T S_ij - (2/3) k delta_ij``;
  ``k = C_I X^2 |S|^2`` (Yoshizawa's closure, as Dalrymple & Rogers 2006); ``C_I = 0``
  leaves the isotropic part to the pressure, as Gotoh et al. (2001) do in ISPH;
* acceleration ``(div T)_i = dT_ij/dx_j`` added to the prediction step.

Both derivatives use the kernel-gradient-corrected (Bonet & Lok 1999) difference form
``grad f_a = sum_b V_b (f_b - f_a) L_a grad_a W_ab``, ``L_a = (sum_b V_b grad_a W_ab (x)
(r_b - r_a))^-1``, the form the engine uses for the pressure gradient: exact for linear
fields on any particle arrangement, so a rigid rotation or a uniform flow has no strain
and no stress even where the support is cut by a wall or the free surface, and a
uniform stress has no divergence. (The thesis's symmetric divergence, eq. 2.28, is
neither near a cut support.) The sums run over fluid and wall particles (``[0,
n_centre)``, walls at their wall velocity); dummy particles are left out. A centre
whose correction matrix is singular (an isolated splash particle) has no strain.

Conventions as :mod:`ispher.engine.operators`: fluid ``[0, n_fluid)``, wall
``[n_fluid, n_centre)``, dummy ``[n_centre, N)``; ``r_ab = r_a - r_b``.
"""
import numpy as np

from .jit import jit, jit_parallel, prange
from .kernel import dwdr_cubic

#: a correction matrix with |det| below this times the square of its trace is singular
SINGULAR = 1e-6


@jit
def corrected_weight(x, volume, factors, a, b, h, norm):
    """``V_b L_a grad_a W_ab`` as (wx, wy); (0, 0) outside the support or for a == b."""
    dx = x[a, 0] - x[b, 0]
    dy = x[a, 1] - x[b, 1]
    r = np.sqrt(dx * dx + dy * dy)
    if r <= 0.0 or r >= 2.0 * h:
        return 0.0, 0.0
    f = volume[b] * dwdr_cubic(r, h, norm) / r
    return (f * (factors[a, 0, 0] * dx + factors[a, 0, 1] * dy),
            f * (factors[a, 1, 0] * dx + factors[a, 1, 1] * dy))


@jit_parallel
def corrected_kernel_factors(x, volume, n_centre, offsets, indices, h, norm):
    """``L_a`` of every centre (n_centre, 2, 2): the inverse transpose of
    ``B_a = sum_b V_b (r_b - r_a) (x) grad_a W_ab`` over the centres ``b < n_centre``,
    so that ``sum_b V_b (f_b - f_a) L_a grad_a W_ab`` is exact for linear ``f``.
    Singular ``B_a`` gives ``L_a = 0``."""
    out = np.zeros((n_centre, 2, 2))
    for a in prange(n_centre):
        b00 = 0.0
        b01 = 0.0
        b10 = 0.0
        b11 = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_centre:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r <= 0.0 or r >= 2.0 * h:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r  # grad_a W = f / V_b * r_ab
            b00 -= dx * f * dx
            b01 -= dx * f * dy
            b10 -= dy * f * dx
            b11 -= dy * f * dy
        det = b00 * b11 - b01 * b10
        tr = b00 + b11
        if abs(det) <= SINGULAR * tr * tr or tr == 0.0:
            continue
        # L = B^-T
        out[a, 0, 0] = b11 / det
        out[a, 0, 1] = -b10 / det
        out[a, 1, 0] = -b01 / det
        out[a, 1, 1] = b00 / det
    return out


@jit_parallel
def sps_eddy_viscosity(x, u, volume, factors, n_centre, offsets, indices, h, norm, cs_x2):
    """Strain rate and eddy viscosity of every centre (thesis eq. 3.30-3.33).

    Returns ``(strain, nu_t)``: ``strain[a] = (S_xx, S_yy, S_xy)`` from the corrected
    velocity gradient, ``nu_t[a] = cs_x2 |S|``, ``|S| = sqrt(2 S_ij S_ij)``,
    ``cs_x2 = (C_s X)^2``.
    """
    strain = np.zeros((n_centre, 3))
    nu_t = np.zeros(n_centre)
    for a in prange(n_centre):
        g00 = 0.0  # du/dx
        g01 = 0.0  # du/dy
        g10 = 0.0  # dv/dx
        g11 = 0.0  # dv/dy
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_centre:
                continue
            wx, wy = corrected_weight(x, volume, factors, a, b, h, norm)
            du = u[b, 0] - u[a, 0]
            dv = u[b, 1] - u[a, 1]
            g00 += du * wx
            g01 += du * wy
            g10 += dv * wx
            g11 += dv * wy
        sxy = 0.5 * (g01 + g10)
        strain[a, 0] = g00
        strain[a, 1] = g11
        strain[a, 2] = sxy
        nu_t[a] = cs_x2 * np.sqrt(2.0 * (g00 * g00 + g11 * g11 + 2.0 * sxy * sxy))
    return strain, nu_t


@jit_parallel
def sps_stress_divergence(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm):
    """``(div T)_a`` of the fluid particles (n_fluid, 2) for ``stress[b] = (T_xx, T_yy, T_xy)``
    by the corrected difference form (zero for a uniform stress, exact for a linear one)."""
    acc = np.zeros((n_fluid, 2))
    for a in prange(n_fluid):
        ax = 0.0
        ay = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_centre:
                continue
            wx, wy = corrected_weight(x, volume, factors, a, b, h, norm)
            txx = stress[b, 0] - stress[a, 0]
            tyy = stress[b, 1] - stress[a, 1]
            txy = stress[b, 2] - stress[a, 2]
            ax += txx * wx + txy * wy
            ay += txy * wx + tyy * wy
        acc[a, 0] = ax
        acc[a, 1] = ay
    return acc


@jit_parallel
def sps_acceleration(x, u, volume, n_fluid, n_centre, offsets, indices, h, norm, cs, ci, mixing_length):
    """SPS turbulence acceleration ``div(tau / rho)`` of the fluid particles (thesis eq. 3.29-3.33).

    ``tau_ij / rho = 2 nu_T S_ij - (2/3) k delta_ij``, ``nu_T = (cs X)^2 |S|``,
    ``k = ci X^2 |S|^2``, ``X = mixing_length``. See the module docstring for the
    discretisation. Returns an (n_fluid, 2) array.
    """
    factors = corrected_kernel_factors(x, volume, n_centre, offsets, indices, h, norm)
    cs_x2 = (cs * mixing_length) ** 2
    strain, nu_t = sps_eddy_viscosity(x, u, volume, factors, n_centre, offsets, indices, h, norm, cs_x2)
    stress = np.empty((n_centre, 3))
    for a in prange(n_centre):
        s_mod2 = 2.0 * (strain[a, 0] ** 2 + strain[a, 1] ** 2 + 2.0 * strain[a, 2] ** 2)
        iso = (2.0 / 3.0) * ci * mixing_length * mixing_length * s_mod2
        stress[a, 0] = 2.0 * nu_t[a] * strain[a, 0] - iso
        stress[a, 1] = 2.0 * nu_t[a] * strain[a, 1] - iso
        stress[a, 2] = 2.0 * nu_t[a] * strain[a, 2]
    return sps_stress_divergence(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm)
