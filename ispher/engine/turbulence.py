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
def _pair(x, a, b, h):
    """``(dx, dy, r)`` of ``r_ab`` and whether b is inside a's kernel support (and not a)."""
    dx = x[a, 0] - x[b, 0]
    dy = x[a, 1] - x[b, 1]
    r = np.sqrt(dx * dx + dy * dy)
    return dx, dy, r, 0.0 < r < 2.0 * h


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
            dx, dy, r, inside = _pair(x, a, b, h)
            if b >= n_centre or not inside:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r  # V_b grad_a W = f r_ab
            b00 -= dx * f * dx
            b01 -= dx * f * dy
            b10 -= dy * f * dx
            b11 -= dy * f * dy
        det = b00 * b11 - b01 * b10
        tr = b00 + b11
        if tr == 0.0 or abs(det) <= SINGULAR * tr * tr:
            continue
        # L = B^-T
        out[a, 0, 0] = b11 / det
        out[a, 0, 1] = -b10 / det
        out[a, 1, 0] = -b01 / det
        out[a, 1, 1] = b00 / det
    return out


@jit_parallel
def corrected_gradient(x, volume, factors, field, n_out, n_centre, offsets, indices, h, norm):
    """``grad f_a = sum_b V_b (f_b - f_a) L_a grad_a W_ab`` of an (n, m) field at the first
    ``n_out`` particles, over the centres ``b < n_centre``: (n_out, m, 2), ``[a, i, j] = df_i/dx_j``."""
    m = field.shape[1]
    out = np.zeros((n_out, m, 2))
    for a in prange(n_out):
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx, dy, r, inside = _pair(x, a, b, h)
            if b >= n_centre or not inside:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r
            wx = f * (factors[a, 0, 0] * dx + factors[a, 0, 1] * dy)
            wy = f * (factors[a, 1, 0] * dx + factors[a, 1, 1] * dy)
            for i in range(m):
                df = field[b, i] - field[a, i]
                out[a, i, 0] += df * wx
                out[a, i, 1] += df * wy
    return out


@jit
def sps_eddy_viscosity(x, u, volume, factors, n_centre, offsets, indices, h, norm, cs_x2):
    """Strain rate and eddy viscosity of every centre (thesis eq. 3.30-3.33).

    Returns ``(strain, nu_t)``: ``strain[a] = (S_xx, S_yy, S_xy)`` (3.32) from the
    corrected velocity gradient (3.33), ``nu_t[a] = cs_x2 |S|`` (3.30),
    ``|S| = sqrt(2 S_ij S_ij)`` (3.31), ``cs_x2 = (C_s X)^2``.
    """
    g = corrected_gradient(x, volume, factors, u, n_centre, n_centre, offsets, indices, h, norm)
    strain = np.empty((n_centre, 3))
    strain[:, 0] = g[:, 0, 0]
    strain[:, 1] = g[:, 1, 1]
    strain[:, 2] = 0.5 * (g[:, 0, 1] + g[:, 1, 0])
    nu_t = cs_x2 * np.sqrt(2.0 * (strain[:, 0] ** 2 + strain[:, 1] ** 2 + 2.0 * strain[:, 2] ** 2))
    return strain, nu_t


@jit
def sps_stress_divergence(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm):
    """``(div T)_a`` of the fluid particles (n_fluid, 2) for ``stress[b] = (T_xx, T_yy, T_xy)``
    by the corrected difference form (zero for a uniform stress, exact for a linear one)."""
    g = corrected_gradient(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm)
    acc = np.empty((n_fluid, 2))
    acc[:, 0] = g[:, 0, 0] + g[:, 2, 1]  # dT_xx/dx + dT_xy/dy
    acc[:, 1] = g[:, 2, 0] + g[:, 1, 1]  # dT_xy/dx + dT_yy/dy
    return acc


@jit
def sps_acceleration(x, u, volume, n_fluid, n_centre, offsets, indices, h, norm, cs, ci, mixing_length):
    """SPS turbulence acceleration ``div(tau / rho)`` of the fluid particles (thesis eq. 3.29-3.33).

    ``tau_ij / rho = 2 nu_T S_ij - (2/3) k delta_ij``, ``nu_T = (cs X)^2 |S|``,
    ``k = ci X^2 |S|^2``, ``X = mixing_length``. See the module docstring for the
    discretisation. Returns the (n_fluid, 2) acceleration and the largest ``nu_T`` of the fluid
    particles (for the viscous time-step limit, thesis 3.18 with ``nu + nu_T``).
    """
    factors = corrected_kernel_factors(x, volume, n_centre, offsets, indices, h, norm)
    cs_x2 = (cs * mixing_length) ** 2
    strain, nu_t = sps_eddy_viscosity(x, u, volume, factors, n_centre, offsets, indices, h, norm, cs_x2)
    s_mod2 = 2.0 * (strain[:, 0] ** 2 + strain[:, 1] ** 2 + 2.0 * strain[:, 2] ** 2)
    iso = (2.0 / 3.0) * ci * mixing_length * mixing_length * s_mod2  # (2/3) k, k = C_I X^2 |S|^2
    stress = np.empty((n_centre, 3))
    stress[:, 0] = 2.0 * nu_t * strain[:, 0] - iso
    stress[:, 1] = 2.0 * nu_t * strain[:, 1] - iso
    stress[:, 2] = 2.0 * nu_t * strain[:, 2]
    nu_t_max = 0.0
    for a in range(n_fluid):
        nu_t_max = max(nu_t_max, nu_t[a])
    return sps_stress_divergence(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm), nu_t_max
