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

The strain rate uses the kernel-gradient-corrected (Bonet & Lok 1999) difference form
``grad u_a = sum_b V_b (u_b - u_a) (x) L_a grad_a W_ab``, ``L_a = (sum_b V_b grad_a W_ab (x)
(r_b - r_a))^-1``, the form the engine uses for the pressure gradient: exact for linear
fields on any particle arrangement, so a rigid rotation or a uniform flow has no strain,
no eddy viscosity and no stress even where the support is cut by a wall or the free
surface.

The stress divergence is the symmetric form of thesis eq. 2.28 (as Lo & Shao 2002 and
Dalrymple & Rogers 2006 write the SPS term) with the same corrected kernel gradient on
both sides of the pair, ``(div T)_a = sum_b V_b (T_a L_a + T_b L_b) grad_a W_ab``: the
negative adjoint of the strain-rate operator (Bonet & Lok 1999, variational consistency).
Hence, on any particle arrangement,

* the pair terms are antisymmetric: the SPS stress conserves total momentum;
* ``sum_a V_a u_a . (div T)_a = -sum_a V_a 2 nu_T,a S_a : S_a <= 0`` (``C_I = 0``): the SPS
  stress only dissipates kinetic energy, as the continuum term does with a traction-free
  surface (the natural boundary condition of the weak form).

Issue 6: the difference form ``sum_b V_b (T_b - T_a) L_a grad_a W_ab`` used before for the
divergence is neither. At a support cut by the free surface ``T_a`` depends on ``u_a``
through ``-u_a (x) g_a``, ``g_a = sum_b V_b L_a grad_a W_ab`` (not 0 at a cut support), and
the ``-T_a g_a`` part of the difference form gives ``d a_a / d u_a ~ +nu_T (|g_a|^2 I + g_a g_a)``,
an anti-diffusion; the symmetric form turns its sign. In the Hu & Kashiwagi dam break
at D0 = 0.01 m a splash particle with three fluid neighbours (|L| ~ 3e3) had
eigenvalues +585 and +2092 1/s of that self-coupling (growth x2 per step), its |S|
went 460 -> 6220 1/s in six steps and it left at 129 m/s (SPS acceleration 2.9e5 m/s^2,
pressure gradient 2 m/s^2). With the symmetric form they are -718 and -2634 1/s.

The sums run over fluid and wall particles (``[0, n_centre)``, walls at their wall
velocity: no-slip), dummy particles are left out. A centre whose support is more
truncated than a quarter plane (:data:`SUPPORT_MIN`; spray, or a particle whose few
neighbours lie nearly on a line) has ``L_a = 0``: no strain, no eddy viscosity and no stress
of its own. A Smagorinsky filter of width X = D0 cannot resolve a velocity gradient there,
and the amplified kernel gradient would make the explicit term far stiffer than the viscous
time-step limit ``0.1 D0^2 / (nu + nu_T)`` allows for. The adjoint pairing still holds with
``L_a = 0`` (the operator stays conservative and dissipative); its neighbours' stress still
acts on it.

Conventions as :mod:`ispher.engine.operators`: fluid ``[0, n_fluid)``, wall
``[n_fluid, n_centre)``, dummy ``[n_centre, N)``; ``r_ab = r_a - r_b``.
"""
import numpy as np

from .jit import jit, jit_parallel, prange
from .kernel import dwdr_cubic

#: a centre resolves a velocity gradient (and gets SPS strain and stress) only if the smallest
#: singular value of its moment matrix ``B_a`` (1 in a full support) is at least this: the
#: quarter-plane support of a fluid corner (0.27 on a square lattice, h = 1.3 D0; a flat free
#: surface has 0.51). Below it (spray, a particle whose few neighbours lie nearly on a line)
#: ``L_a`` amplifies the kernel gradient without bound and the explicit SPS term gets
#: eigenvalues far beyond the viscous time-step limit (issue 6: 291 nu_T / D0^2 with the
#: splash particles, 3.7 nu_T / D0^2 without them, in the dam-break state that failed).
SUPPORT_MIN = 0.25


@jit
def _distance(dx, dy, h):
    """``|r_ab|`` of ``r_ab = (dx, dy)`` and whether b is inside a's kernel support (and not a). Scalars
    only: a compiled helper that takes arrays pays a reference count on each per call, per pair here."""
    r = np.sqrt(dx * dx + dy * dy)
    return r, 0.0 < r < 2.0 * h


@jit_parallel
def corrected_kernel_factors(x, volume, n_centre, offsets, indices, h, norm):
    """``L_a`` of every centre (n_centre, 2, 2): the inverse transpose of
    ``B_a = sum_b V_b (r_b - r_a) (x) grad_a W_ab`` over the centres ``b < n_centre``,
    so that ``sum_b V_b (f_b - f_a) L_a grad_a W_ab`` is exact for linear ``f`` (the kernel-gradient
    correction of Bonet & Lok 1999, as in ``operators.renormalised_pressure_gradient``).
    A support more truncated than a quarter plane (smallest singular value of ``B_a`` below
    :data:`SUPPORT_MIN`, singular ``B_a`` included) gives ``L_a = 0``: no strain, no stress."""
    out = np.zeros((n_centre, 2, 2))
    for a in prange(n_centre):
        b00 = 0.0
        b01 = 0.0
        b10 = 0.0
        b11 = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r, inside = _distance(dx, dy, h)
            if b >= n_centre or not inside:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r  # V_b grad_a W = f r_ab
            b00 -= dx * f * dx
            b01 -= dx * f * dy
            b10 -= dy * f * dx
            b11 -= dy * f * dy
        det = b00 * b11 - b01 * b10
        # singular values of B: s^2 = (F +- sqrt(F^2 - 4 det^2)) / 2, F = |B|_F^2
        fro = b00 * b00 + b01 * b01 + b10 * b10 + b11 * b11
        s_min2 = 0.5 * (fro - np.sqrt(max(fro * fro - 4.0 * det * det, 0.0)))
        if det == 0.0 or s_min2 < SUPPORT_MIN * SUPPORT_MIN:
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
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r, inside = _distance(dx, dy, h)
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
def strain_rate(x, u, volume, factors, n_out, n_centre, offsets, indices, h, norm):
    """Strain rate of the first ``n_out`` particles (thesis eq. 3.31-3.33): ``(strain, modulus)``,
    ``strain[a] = (S_xx, S_yy, S_xy)`` (3.32) from the corrected velocity gradient (3.33) over the
    centres ``b < n_centre``, ``modulus[a] = |S| = sqrt(2 S_ij S_ij)`` (3.31)."""
    g = corrected_gradient(x, volume, factors, u, n_out, n_centre, offsets, indices, h, norm)
    strain = np.empty((n_out, 3))
    strain[:, 0] = g[:, 0, 0]
    strain[:, 1] = g[:, 1, 1]
    strain[:, 2] = 0.5 * (g[:, 0, 1] + g[:, 1, 0])
    return strain, np.sqrt(2.0 * (strain[:, 0] ** 2 + strain[:, 1] ** 2 + 2.0 * strain[:, 2] ** 2))


@jit
def sps_eddy_viscosity(x, u, volume, factors, n_centre, offsets, indices, h, norm, cs_x2):
    """Strain rate and eddy viscosity of every centre (thesis eq. 3.30-3.33).

    Returns ``(strain, nu_t)``: ``strain[a] = (S_xx, S_yy, S_xy)`` (:func:`strain_rate`),
    ``nu_t[a] = cs_x2 |S|`` (3.30), ``cs_x2 = (C_s X)^2``.
    """
    strain, modulus = strain_rate(x, u, volume, factors, n_centre, n_centre, offsets, indices, h, norm)
    return strain, cs_x2 * modulus


@jit_parallel
def sps_stress_divergence(x, volume, factors, stress, n_fluid, n_centre, offsets, indices, h, norm):
    """``(div T)_a`` of the fluid particles (n_fluid, 2) for ``stress[b] = (T_xx, T_yy, T_xy)``:
    the symmetric form (thesis eq. 2.28) with corrected kernel gradients on both sides,

    ``(div T)_a = sum_b V_b (T_a L_a + T_b L_b) grad_a W_ab``,

    the negative adjoint of :func:`corrected_gradient` in the volume-weighted inner product
    (Bonet & Lok 1999): ``sum_a V_a u_a . (div T)_a = -sum_a V_a T_a : (grad u)_a`` for every
    velocity field, so the pair terms are antisymmetric (``V_a V_b (...)`` changes sign under
    ``a <-> b``: total momentum is conserved) and the SPS work ``-sum V_a 2 nu_T,a S_a : S_a`` is
    never positive (the stress can only dissipate). At a cut support it carries the
    traction-free (natural) boundary term, as the weak form does; in a full support it
    is exact for a linear stress."""
    acc = np.zeros((n_fluid, 2))
    for a in prange(n_fluid):
        ax = 0.0
        ay = 0.0
        la00 = factors[a, 0, 0]
        la01 = factors[a, 0, 1]
        la10 = factors[a, 1, 0]
        la11 = factors[a, 1, 1]
        ta0 = stress[a, 0]
        ta1 = stress[a, 1]
        ta2 = stress[a, 2]
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r, inside = _distance(dx, dy, h)
            if b >= n_centre or not inside:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r  # V_b grad_a W_ab = f r_ab
            # w_a = L_a V_b grad_a W_ab, w_b = L_b V_b grad_a W_ab (= -L_b V_b grad_b W_ba)
            wax = f * (la00 * dx + la01 * dy)
            way = f * (la10 * dx + la11 * dy)
            wbx = f * (factors[b, 0, 0] * dx + factors[b, 0, 1] * dy)
            wby = f * (factors[b, 1, 0] * dx + factors[b, 1, 1] * dy)
            ax += ta0 * wax + ta2 * way + stress[b, 0] * wbx + stress[b, 2] * wby
            ay += ta2 * wax + ta1 * way + stress[b, 2] * wbx + stress[b, 1] * wby
        acc[a, 0] = ax
        acc[a, 1] = ay
    return acc


@jit
def sps_acceleration(x, u, volume, n_fluid, n_centre, offsets, indices, h, norm, cs, ci, mixing_length):
    """SPS turbulence acceleration ``div(tau / rho)`` of the fluid particles (thesis eq. 3.29-3.33).

    ``tau_ij / rho = 2 nu_T S_ij - (2/3) k delta_ij``, ``nu_T = (cs X)^2 |S|``,
    ``k = ci X^2 |S|^2``, ``X = mixing_length``. See the module docstring for the
    discretisation (corrected strain rate, its adjoint symmetric divergence). Returns the
    (n_fluid, 2) acceleration and the largest ``nu_T`` of the fluid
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
