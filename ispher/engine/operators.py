"""SPH operators over a full CSR neighbour list (PHYSICS.md "SPH operators").

Conventions: particles ``[0, n_fluid)`` are fluid, ``[n_fluid, n_centre)`` wall
particles, ``[n_centre, N)`` dummy particles. ``r_ab = r_a - r_b`` and
``grad_a W_ab = dW/dr (r_ab) r_ab / |r_ab|``, so ``r_ab . grad_a W_ab = r dW/dr``.
Every pass loops over the neighbour list of a centre and only writes that centre's
entry (gather), so all passes are ``prange``-parallel without races.

The list holds the pairs within 2h plus the Verlet skin (a sixth of them lie beyond 2h on a square
lattice, half beyond the shifting kernel's support): each pass drops a pair with ``r^2`` past
:func:`support2` before its square root and kernel, which gives the same sums bit for bit (the
kernel is exactly zero there).

Passes that take a ``skip`` mask (length N) ignore neighbours ``b`` with ``skip[b]``
set: the dry boundary particles above a free surface, which stand for air (see
:meth:`ispher.step.ISPHStep._surface_model`).
"""
import numpy as np

from .jit import jit, jit_parallel, prange
from .kernel import dwdr_cubic, w_cubic


@jit
def support2(h):
    """A bound on ``r^2`` past which the cubic spline of smoothing length ``h`` is exactly zero: ``(2h)^2``
    raised by 1e-9, so that no pair the kernel's own test ``r / h < 2`` keeps is dropped by rounding."""
    return 4.0 * h * h * (1.0 + 1e-9)


@jit_parallel
def summation_density(x, mass, n_centre, offsets, indices, h, norm):
    """``rho_a = sum_b m_b W_ab`` with the self term (thesis eq. 2.18)."""
    rho = np.empty(n_centre)
    w0 = w_cubic(0.0, h, norm)
    cut2 = support2(h)
    for a in prange(n_centre):
        s = mass[a] * w0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 < cut2:
                s += mass[b] * w_cubic(np.sqrt(r2), h, norm)
        rho[a] = s
    return rho


@jit_parallel
def summation_density_triple(x1, x2, x3, mass, n_centre, offsets, indices, h, norm):
    """:func:`summation_density` at three arrangements ``x1``, ``x2``, ``x3`` of the same particles in one pass
    over the neighbour list (valid for all three); each result equals a separate call's bit for bit."""
    rho1 = np.empty(n_centre)
    rho2 = np.empty(n_centre)
    rho3 = np.empty(n_centre)
    w0 = w_cubic(0.0, h, norm)
    cut2 = support2(h)
    for a in prange(n_centre):
        s1 = mass[a] * w0
        s2 = mass[a] * w0
        s3 = mass[a] * w0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x1[a, 0] - x1[b, 0]
            dy = x1[a, 1] - x1[b, 1]
            r2 = dx * dx + dy * dy
            if r2 < cut2:
                s1 += mass[b] * w_cubic(np.sqrt(r2), h, norm)
            dx = x2[a, 0] - x2[b, 0]
            dy = x2[a, 1] - x2[b, 1]
            r2 = dx * dx + dy * dy
            if r2 < cut2:
                s2 += mass[b] * w_cubic(np.sqrt(r2), h, norm)
            dx = x3[a, 0] - x3[b, 0]
            dy = x3[a, 1] - x3[b, 1]
            r2 = dx * dx + dy * dy
            if r2 < cut2:
                s3 += mass[b] * w_cubic(np.sqrt(r2), h, norm)
        rho1[a] = s1
        rho2[a] = s2
        rho3[a] = s3
    return rho1, rho2, rho3


@jit_parallel
def position_divergence(x, volume, n_centre, offsets, indices, h, norm):
    """The position divergence of Lee et al. (2008), ``(div r)_a = -sum_b V_b r_ab . grad_a W_ab``.

    It is ~2 in the 2D interior whatever the compaction (it uses the neighbours' own volumes)
    and about 1 on a flat free surface; thesis section 3.6.2 cites it as a surface criterion.
    The step sums it in :func:`wet_support_and_divergence`'s pass, bit for bit the same; this pass
    of its own is the reference that fused one is tested against.
    """
    div_r = np.empty(n_centre)
    cut2 = support2(h)
    for a in prange(n_centre):
        sr = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            r = np.sqrt(r2)
            if r <= 0.0:
                continue
            f = dwdr_cubic(r, h, norm) / r  # grad_a W_ab = f * r_ab
            sr -= volume[b] * (dx * dx + dy * dy) * f
        div_r[a] = sr
    return div_r


@jit_parallel
def density_divergence_and_wall_side(x, u, mass, n_fluid, n_centre, offsets, indices, h, norm, wall_of, wall_normal,
                                     wall_normal2):
    """The after-correction diagnostics in one pass: the summation density and the velocity divergence of
    every centre (thesis eq. 4.2, 5.2), and each fluid particle's signed distance from the wall line at its
    nearest boundary particle.

    The side: ``wall_of[j - n_fluid]`` maps any boundary particle ``j`` to its wall particle,
    ``wall_normal`` (per wall particle, unit, into the fluid). A negative value means the particle
    sits behind a wall: it crossed it. ``+inf`` when no boundary particle is in the list. At a
    convex corner (``wall_normal2`` differs) the solid is behind both segments, so the distance is
    the larger of the two. The nearest boundary particle is the one :func:`_nearest_wall_particle`
    finds (ties to the first in list order).
    """
    rho = np.empty(n_centre)
    div_u = np.empty(n_centre)
    side = np.full(n_fluid, np.inf)
    w0 = w_cubic(0.0, h, norm)
    cut2 = support2(h)
    for a in prange(n_centre):
        s = mass[a] * w0
        su = 0.0
        fluid = a < n_fluid
        best = np.inf
        bbest = -1
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if fluid and b >= n_fluid and r2 < best:  # the nearest boundary particle, as _nearest_in_range
                best = r2
                bbest = b
            if r2 >= cut2:
                continue
            r = np.sqrt(r2)
            s += mass[b] * w_cubic(r, h, norm)
            if r > 0.0:
                f = dwdr_cubic(r, h, norm) / r
                su += mass[b] * ((u[b, 0] - u[a, 0]) * dx + (u[b, 1] - u[a, 1]) * dy) * f
        rho[a] = s
        div_u[a] = su / s
        if bbest >= 0:
            w = wall_of[bbest - n_fluid]
            rx = x[a, 0] - x[w, 0]
            ry = x[a, 1] - x[w, 1]
            i = w - n_fluid
            side[a] = max(rx * wall_normal[i, 0] + ry * wall_normal[i, 1],
                          rx * wall_normal2[i, 0] + ry * wall_normal2[i, 1])
    return rho, div_u, side


@jit_parallel
def laminar_viscosity(x, u, rho, mass, n_fluid, n_centre, offsets, indices, h, norm, nu, eta2, no_slip):
    """Laminar viscous acceleration of the fluid particles (thesis eq. 2.34; Lo & Shao 2002, Morris et al. 1997).

    ``(nu lap u)_a = sum_b m_b 4 nu / (rho_a + rho_b) (r_ab . grad_a W_ab) / (|r_ab|^2 + eta^2) u_ab``,
    ``eta^2 = (0.1 h)^2``. Boundary particles carry their wall velocity; with
    ``no_slip`` false they are left out (free slip).
    """
    acc = np.zeros((n_fluid, 2))
    cut2 = support2(h)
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
            if r2 >= cut2:
                continue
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


@jit
def _nearest_in_range(x, a, offsets, indices, lo, hi):
    """``(b, |r_ab|^2)`` of the neighbour of ``a`` nearest to it with ``lo <= b < hi``, ``a`` itself
    left out (``(-1, inf)`` when none is in the list); ties go to the first in list order."""
    best = np.inf
    bbest = -1
    for k in range(offsets[a], offsets[a + 1]):
        b = indices[k]
        if b < lo or b >= hi or b == a:
            continue
        dx = x[a, 0] - x[b, 0]
        dy = x[a, 1] - x[b, 1]
        d2 = dx * dx + dy * dy
        if d2 < best:
            best = d2
            bbest = b
    return bbest, best


@jit
def _nearest_wall_particle(x, a, n_fluid, offsets, indices, wall_of):
    """The wall particle of the boundary particle nearest to fluid particle ``a`` (-1: none in range)."""
    b, _ = _nearest_in_range(x, a, offsets, indices, n_fluid, x.shape[0])
    return wall_of[b - n_fluid] if b >= 0 else -1


@jit_parallel
def wall_contact(x, u, n_fluid, offsets, indices, wall_of, wall_normal, wall_normal2, line_offset, min_distance):
    """Put fluid particles closer than ``min_distance`` to a wall line back at that distance.

    The wall line lies ``line_offset`` (half the wall spacing) in front of the wall
    particles; the distance is measured along the normal of the nearest boundary
    particle's wall particle (as :func:`density_divergence_and_wall_side`). A corrected particle
    also loses its velocity component into the wall (fixed walls). Returns a flag per
    fluid particle (1 = corrected). Not a physical model: a last-resort contact that
    keeps a particle which the pressure did not stop from tunnelling through the dummy
    layers (a pure divergence-free source, alpha = 0, has nothing that restores positions).
    At a convex corner the nearest wall particle stands for two segments (``wall_normal2``):
    the particle is in front of the solid if it is in front of either, so the larger
    distance counts, along its normal (with one normal, the fluid beside a step's vertical
    face was measured against the step's top and pushed up into its neighbours: 1.5 MPa).
    """
    hit = np.zeros(n_fluid, np.int8)
    for a in prange(n_fluid):
        wbest = _nearest_wall_particle(x, a, n_fluid, offsets, indices, wall_of)
        if wbest < 0:
            continue
        w = wbest - n_fluid
        rx = x[a, 0] - x[wbest, 0]
        ry = x[a, 1] - x[wbest, 1]
        nx = wall_normal[w, 0]
        ny = wall_normal[w, 1]
        d1 = rx * nx + ry * ny
        d2 = rx * wall_normal2[w, 0] + ry * wall_normal2[w, 1]
        if d2 > d1:
            nx = wall_normal2[w, 0]
            ny = wall_normal2[w, 1]
            d1 = d2
        dist = d1 - line_offset
        if dist < min_distance:
            x[a, 0] += (min_distance - dist) * nx
            x[a, 1] += (min_distance - dist) * ny
            un = u[a, 0] * nx + u[a, 1] * ny
            if un < 0.0:
                u[a, 0] -= un * nx
                u[a, 1] -= un * ny
            hit[a] = 1
    return hit


@jit_parallel
def nearest_fluid_distance(x, n_fluid, offsets, indices):
    """Distance from each fluid particle to its nearest fluid neighbour in the list (inf if none)."""
    out = np.full(n_fluid, np.inf)
    for a in prange(n_fluid):
        _, d2 = _nearest_in_range(x, a, offsets, indices, 0, n_fluid)
        out[a] = np.sqrt(d2)
    return out


@jit_parallel
def fluid_boundary_sums(x, volume, n_fluid, n_centre, offsets, indices, h, norm, first=0):
    """Shepard sums ``sum_b V_b W_ab`` (self included) split into fluid and boundary neighbours, of the
    centres from ``first`` on (the entries before it are left at 0)."""
    s_f = np.zeros(n_centre)
    s_b = np.zeros(n_centre)
    w0 = w_cubic(0.0, h, norm)
    cut2 = support2(h)
    for a in prange(first, n_centre):
        sf = 0.0
        sb = 0.0
        if a < n_fluid:
            sf = volume[a] * w0
        else:
            sb = volume[a] * w0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            w = w_cubic(np.sqrt(r2), h, norm)
            if b < n_fluid:
                sf += volume[b] * w
            else:
                sb += volume[b] * w
        s_f[a] = sf
        s_b[a] = sb
    return s_f, s_b


@jit_parallel
def near_flagged(x, flag, n_fluid, n_centre, offsets, indices, radius):
    """Centres that are flagged themselves or have a flagged fluid particle closer than ``radius``."""
    out = np.zeros(n_centre, np.bool_)
    s2 = radius * radius
    for a in prange(n_centre):
        if flag[a]:
            out[a] = True
            continue
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if b >= n_fluid or not flag[b]:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            if dx * dx + dy * dy < s2:
                out[a] = True
                break
    return out


@jit_parallel
def wet_support_and_divergence(x, u, v, rho, mass, volume, volume_r, skip, n_centre, offsets, indices, h, norm):
    """The kernel support present around each centre, and the velocity divergence of two fields, in one pass
    over the neighbours not skipped (``skip[b]``: absent); and, over all neighbours, the position
    divergence with the volumes ``volume_r`` (:func:`position_divergence`).

    Support: the Shepard sum ``S_a = sum_b V_b W_ab`` (self included; 1 with full support),
    ``grad S_a = sum_b V_b grad_a W_ab``, which points into the fluid where the support is cut
    by a free surface, and the number of neighbours within 2h (self excluded; 20 on a full
    square lattice at h = 1.3 D0).

    Divergence: ``(div u)_a = (1/rho_a) sum_b m_b (u_b - u_a) . grad_a W_ab`` (difference form,
    consistent with thesis eq. 2.22-2.23), and the same of ``v``. Every sum runs in list order
    as a pass of its own would, so each result is the same bit for bit.

    Returns ``(S, grad S, count, div u, div v, div r)``.
    """
    div_r = np.empty(n_centre)
    sh = np.zeros(n_centre)
    gs = np.zeros((n_centre, 2))
    count = np.zeros(n_centre, np.int64)
    div_u = np.empty(n_centre)
    div_v = np.empty(n_centre)
    w0 = w_cubic(0.0, h, norm)
    cut2 = support2(h)
    for a in prange(n_centre):
        s = volume[a] * w0
        gx = 0.0
        gy = 0.0
        su = 0.0
        sv = 0.0
        sr = 0.0
        c = 0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            r = np.sqrt(r2)
            if r <= 0.0:
                continue
            dw = dwdr_cubic(r, h, norm)
            f = dw / r  # grad_a W_ab = f * r_ab
            sr -= volume_r[b] * (dx * dx + dy * dy) * f
            if skip[b]:
                continue
            su += mass[b] * ((u[b, 0] - u[a, 0]) * dx + (u[b, 1] - u[a, 1]) * dy) * f
            sv += mass[b] * ((v[b, 0] - v[a, 0]) * dx + (v[b, 1] - v[a, 1]) * dy) * f
            if r >= 2.0 * h:
                continue
            s += volume[b] * w_cubic(r, h, norm)
            fv = volume[b] * dw / r
            gx += fv * dx
            gy += fv * dy
            c += 1
        sh[a] = s
        gs[a, 0] = gx
        gs[a, 1] = gy
        count[a] = c
        div_u[a] = su / rho[a]
        div_v[a] = sv / rho[a]
        div_r[a] = sr
    return sh, gs, count, div_u, div_v, div_r


@jit
def interface_jump(a, b, medium, rel, drag_force):
    """What to add to fluid particle b's pressure to carry it onto fluid particle a's side of a
    porous interface (0 in the same medium): ``rel_b . K_b`` for a in clear water and b in a
    bed, ``-rel_b . K_a`` for a in a bed and b in clear water (``rel``, ``drag_force`` = K:
    :meth:`ispher.porous.media.PorousMedia.pressure_jump`; the kink is explained in
    :func:`renormalised_pressure_gradient`)."""
    if medium[a] == medium[b]:
        return 0.0
    if medium[a] < 0:
        return rel[b, 0] * drag_force[b, 0] + rel[b, 1] * drag_force[b, 1]
    if medium[b] < 0:
        return -(rel[b, 0] * drag_force[a, 0] + rel[b, 1] * drag_force[a, 1])
    return 0.0


#: smallest eigenvalue of the gradient-correction moment matrix, as a fraction of the largest
MIN_EIGEN_RATIO = 0.1


@jit_parallel
def renormalised_pressure_gradient(x, p, volume, skip, rho0, n_fluid, offsets, indices, h, norm, t_ghost, r_ghost,
                                   medium, rel, drag_force):
    """Kernel-gradient-corrected difference gradient (Bonet & Lok 1999) with free-surface ghosts.

    ``(grad P)_a = L_a [sum_b V_b (P_b - P_a) grad_a W_ab + P_a r_ghost[a]]`` with
    ``L_a = [sum_b V_b grad_a W_ab (r_b - r_a)^T + T_ghost[a]]^-1`` (``t_ghost`` as xx, xy, yy),
    over the neighbours not skipped. Exact for any linear pressure field on any particle
    arrangement, and zero for a uniform one: unlike the symmetric form (thesis 2.26) it has
    no ``2 P_a sum_b V_b grad W_ab`` term, whose stiffness is negative for some lattice modes
    of the cubic spline at h = 1.3 D0 (a square lattice at rest under pressure is unstable).
    The ghost terms fill the support missing beyond a free surface with the linear
    extrapolation of ``P_a`` to ``P = 0`` on the surface (see ``ISPHStep._surface_model``).
    An ill-conditioned moment matrix (spray: a one-sided or nearly collinear support) has
    its small eigenvalue lifted to ``MIN_EIGEN_RATIO`` of the large one, so the correction
    amplifies by at most 1/MIN_EIGEN_RATIO (before: any det > 1e-3 tr^2 passed, and a
    droplet landing on the bulk was measured leaving at 22 m/s).

    Across a porous interface (``medium``: each fluid particle's zone, -1 in clear water; empty:
    none) the normal gradient of P jumps by the bed's drag force density ``drag_force`` =
    rho0 D u / n (thesis 6.4 on both sides), and a plain sum smears that kink over 2h (a Darcy
    column then reads 8.5 % too high just under the interface, docs/porous.md). Given
    ``medium``, a fluid neighbour b in the other medium counts with its pressure carried onto
    a's side of the kink (the ghost-fluid treatment of a jump in the normal derivative, Liu,
    Fedkiw & Kang 2000): ``P_b + rel_b . K_b`` for a in clear water, ``P_b - rel_b . K_a`` for a
    in the bed, ``rel_b`` = b's offset from the nearest interface point. Both are still
    neighbours, so the particles keep each other apart across the interface (leaving them out
    makes a one-sided gradient that is unstable at alpha = 1). Walls and dummies count as they
    are. Returns ``grad P / rho0``.
    """
    g = np.zeros((n_fluid, 2))
    porous = medium.shape[0] != 0
    cut2 = support2(h)
    for a in prange(n_fluid):
        gx = 0.0
        gy = 0.0
        txx = t_ghost[a, 0]
        txy = t_ghost[a, 1]
        tyy = t_ghost[a, 2]
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if skip[b]:
                continue
            pb = p[b]
            if porous and b < n_fluid:
                pb += interface_jump(a, b, medium, rel, drag_force)
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            r = np.sqrt(r2)
            if r <= 0.0 or r >= 2.0 * h:
                continue
            f = volume[b] * dwdr_cubic(r, h, norm) / r  # V_b grad_a W_ab = f r_ab
            c = f * (pb - p[a])
            gx += c * dx
            gy += c * dy
            txx -= f * dx * dx  # V_b grad_a W_ab (r_b - r_a)^T = -f r_ab r_ab^T
            txy -= f * dx * dy
            tyy -= f * dy * dy
        gx += p[a] * r_ghost[a, 0]
        gy += p[a] * r_ghost[a, 1]
        # the moment matrix is positive semi-definite; with a one-sided or nearly collinear
        # support (spray) its small eigenvalue would amplify the sum without bound: it is
        # lifted to MIN_EIGEN_RATIO of the large one (no change where the support is complete)
        half = 0.5 * (txx + tyy)
        root = np.sqrt(max(half * half - (txx * tyy - txy * txy), 0.0))
        lam_max = half + root
        lift = max(MIN_EIGEN_RATIO * lam_max - (half - root), 0.0)
        txx += lift
        tyy += lift
        det = txx * tyy - txy * txy
        if lam_max > 0.0 and det > 0.0:
            g[a, 0] = (tyy * gx - txy * gy) / det / rho0
            g[a, 1] = (txx * gy - txy * gx) / det / rho0
        else:
            g[a, 0] = gx / rho0
            g[a, 1] = gy / rho0
    return g


@jit_parallel
def concentration_gradient(x, volume, skip, active, n_fluid, offsets, indices, hs, norm_s):
    """``grad C_a = sum_b V_b grad_a W(r_ab, hs)`` of the fluid particles with ``active[a]`` (zero for the
    others): the gradient Fickian shifting moves particles down (:func:`shift_from_gradient`).

    ``hs`` is the shifting kernel's own smoothing length, chosen so that a square lattice is a
    stable equilibrium of the shift (the lattice sum of the Hessian of W must be positive
    semi-definite: true at 0.9 D0, false at 1.3 D0, where shifting would amplify diagonal and
    checkerboard modes). Two shifts with different coefficients at the same positions share it.
    """
    grad = np.zeros((n_fluid, 2))
    cut2 = support2(hs)
    for a in prange(n_fluid):
        if not active[a]:
            continue
        gx = 0.0
        gy = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = indices[k]
            if skip[b]:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            r = np.sqrt(r2)
            if r <= 0.0 or r >= 2.0 * hs:
                continue
            f = volume[b] * dwdr_cubic(r, hs, norm_s) / r
            gx += f * dx
            gy += f * dy
        grad[a, 0] = gx
        grad[a, 1] = gy
    return grad


@jit_parallel
def shift_from_gradient(grad, normal, tangential_only, hs, coeff, cap):
    """Fickian particle shifting ``dr_a = -D_a grad C_a`` (Xu et al. 2009; Lind et al. 2012),
    ``D_a = coeff[a] hs^2``, from :func:`concentration_gradient`. Particles with ``tangential_only`` set
    (near a free surface, whose truncated support gives a spurious outward ``grad C``) shift along the
    surface (unit ``normal``) only. Each shift is capped at ``cap``."""
    n = grad.shape[0]
    dr = np.zeros((n, 2))
    for a in prange(n):
        if coeff[a] <= 0.0:
            continue
        sx = -coeff[a] * hs * hs * grad[a, 0]
        sy = -coeff[a] * hs * hs * grad[a, 1]
        if tangential_only[a]:
            sn = sx * normal[a, 0] + sy * normal[a, 1]
            sx -= sn * normal[a, 0]
            sy -= sn * normal[a, 1]
        s = np.sqrt(sx * sx + sy * sy)
        if s > cap:
            sx *= cap / s
            sy *= cap / s
        dr[a, 0] = sx
        dr[a, 1] = sy
    return dr
