"""One projection time step of the mixed-source ISPH (PHYSICS.md "Projection step", thesis 3.2-3.7).

The step does no I/O and owns no time bookkeeping: ``ISPHStep.advance(dt)`` moves
the particles by one step and returns what happened (:class:`StepReport`); the
run (:mod:`ispher.simulation`) owns time, Δt, output, probes and guards.

1. predict without pressure: ``u* = u + (g + nu lap u) dt``, ``r* = r + u* dt``;
2. at ``r*``: summation density ``rho*``, ``div u*``, position divergence, free-surface flags;
3. PPE with the mixed source (thesis eq. 4.1 / 5.1)
   ``div(grad P / rho0) = alpha (rho0 - rho*)/(rho0 dt^2) + (1 - alpha) div(u*)/dt``;
4. correct ``u = u* - (grad P / rho) dt``; 5. move ``r = r + (u_old + u) dt / 2``.

The density term sees only genuine compression by default
(``ppe.density_source: compression``): a particle whose kernel support is cut by
the free surface or a wall top has ``rho* < rho0`` without being stretched, and
``delta / dt^2`` of such deficits dominates the source (PHYSICS.md, pitfalls), so
only ``rho* > rho0`` enters ``min(rho0 - rho*, 0)``. ``full`` uses the thesis's form as written.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .engine import operators as ops
from .engine.kernel import kernel_norm
from .engine.neighbours import build_neighbour_list, cell_order
from .ppe.assembly import assemble_ppe_matrix, pin_rows, unanchored_rows
from .ppe.solver import PPESolver


class SimulationFailed(RuntimeError):
    """A guard fired: the state can no longer be trusted. ``guard`` names which one."""

    def __init__(self, guard: str, message: str):
        super().__init__(message)
        self.guard = guard


@dataclass
class StepReport:
    ppe_iterations: int
    ppe_residual: float
    ppe_converged: bool
    n_unknowns: int
    n_free_surface: int
    E_den: float
    E_div: float
    v_max: float
    new_crossings: int


@dataclass
class PhaseTimer:
    seconds: dict = field(default_factory=lambda: {k: 0.0 for k in (
        "neighbours", "operators", "ppe_assembly", "amg_setup", "cg_solve")})

    def add(self, phase, t0):
        t1 = time.perf_counter()
        self.seconds[phase] = self.seconds.get(phase, 0.0) + (t1 - t0)
        return t1


class ISPHStep:
    """The numerics of one step, configured once from the case."""

    #: Verlet skin of the neighbour list, in D0; one list serves r, r* and r_new.
    SKIN = 0.3
    #: re-sort fluid particles by cell every this many list rebuilds
    RESORT_EVERY = 20
    POSITION_UPDATE = "average"
    SHIFT = 0.0
    AIR = False

    def _lattice_laplacian_sum(self):
        """``sum_b k_ab / V_a`` over a full fluid lattice at rest (the Laplacian row of a particle with full support)."""
        from .engine.kernel import dwdr_cubic
        d0, h = self.scene.spacing, self.h
        v = d0 * d0
        n = int(np.ceil(2 * h / d0)) + 1
        s = 0.0
        for i in range(-n, n + 1):
            for j in range(-n, n + 1):
                r = float(np.hypot(i, j) * d0)
                if 0 < r < 2 * h:
                    s += -2.0 * v * r * dwdr_cubic(r, h, self.norm) / (r * r + self.eta2) / self.rho0
        return s

    def __init__(self, case, particles, scene):
        self.case = case
        self.P = particles
        self.scene = scene
        self.h = scene.h
        self.norm = kernel_norm(self.h)
        self.eta2 = (0.1 * self.h) ** 2
        self.rho0 = case.fluid.density
        self.g = np.asarray(case.fluid.gravity, float)
        self.nu = case.fluid.viscosity
        self.viscous = case.physics.viscosity == "laminar" and self.nu > 0.0
        self.no_slip = bool(case.boundaries.no_slip)
        self.alpha = float(case.ppe.alpha)
        self.compression_only = case.ppe.density_source == "compression"
        self.beta = case.free_surface.beta
        self.div_r_min = case.free_surface.div_r
        self.skin = self.SKIN * scene.spacing
        self.cutoff = 2.0 * self.h + self.skin
        self.stop_on_ppe_failure = case.ppe.on_failure == "stop"
        self.solver = PPESolver(tol=case.ppe.tol, max_iter=case.ppe.max_iter,
                                preconditioner=case.ppe.preconditioner)
        self.timer = PhaseTimer()
        self.shift_coeff = self.SHIFT
        self.air_sum = self._lattice_laplacian_sum() if self.AIR else 0.0
        self.crossed = np.zeros(particles.n, bool)  # indexed by particle id
        self.volume0 = particles.mass / self.rho0
        self._x_ref = None
        self._nlist = None
        self._rebuilds = 0
        self.last_solve = None

    # -- neighbour list ---------------------------------------------------
    def _list_for(self, x):
        """A neighbour list valid at positions ``x`` (rebuilt when a particle moved > skin/2)."""
        t0 = time.perf_counter()
        nf = self.P.n_fluid
        if self._nlist is not None:
            disp = np.max(np.abs(x[:nf] - self._x_ref[:nf])) * np.sqrt(2.0) if nf else 0.0
            if disp <= 0.5 * self.skin:
                return self._nlist
        self._nlist = build_neighbour_list(x, self.P.n_centre, self.cutoff)
        self._x_ref = x.copy()
        self._rebuilds += 1
        self.timer.add("neighbours", t0)
        return self._nlist

    def maybe_resort(self):
        """Sort the fluid block by cell for memory locality (call between steps)."""
        if self._rebuilds < self.RESORT_EVERY:
            return
        t0 = time.perf_counter()
        nf = self.P.n_fluid
        order = cell_order(self.P.x[:nf], self.cutoff)
        self.P.permute_fluid(order)
        self.volume0[:nf] = self.volume0[:nf][order]
        self._nlist = None
        self._rebuilds = 0
        self.timer.add("neighbours", t0)

    # -- the step ---------------------------------------------------------
    def advance(self, dt: float) -> StepReport:
        P = self.P
        nf, nc, n = P.n_fluid, P.n_centre, P.n
        h, norm, rho0 = self.h, self.norm, self.rho0
        x, u = P.x, P.u

        # 1. prediction at r^t
        offsets, indices = self._list_for(x)
        t0 = time.perf_counter()
        acc = np.broadcast_to(self.g, (nf, 2)).copy()
        if self.viscous:
            acc += ops.laminar_viscosity(x, u, P.rho, P.mass, nf, nc, offsets, indices, h, norm,
                                         self.nu, self.eta2, self.no_slip)
        u_star = u.copy()
        u_star[:nf] += acc * dt
        x_star = x.copy()
        x_star[:nf] += u_star[:nf] * dt
        t0 = self.timer.add("operators", t0)

        # 2. intermediate density, divergences and free surface at r*
        offsets, indices = self._list_for(x_star)
        t0 = time.perf_counter()
        rho_star = ops.summation_density(x_star, P.mass, nc, offsets, indices, h, norm)
        volume = self.volume0.copy()
        volume[:nf] = P.mass[:nf] / rho_star[:nf]
        div_u, div_r = ops.velocity_and_position_divergence(
            x_star, u_star, rho_star, P.mass, volume, nc, offsets, indices, h, norm)
        surface = rho_star < self.beta * rho0
        surface[:nf] |= div_r[:nf] < self.div_r_min
        t0 = self.timer.add("operators", t0)

        # 3. PPE: assemble M p = -V source on the non-surface fluid and wall particles
        unknown = np.flatnonzero(~surface)
        row_of = np.full(nc, -1, np.int64)
        row_of[unknown] = np.arange(unknown.size)
        drho = rho0 - rho_star
        if self.compression_only:
            np.minimum(drho, 0.0, out=drho)
        source = self.alpha * drho / (rho0 * dt * dt) + (1.0 - self.alpha) * div_u / dt
        rhs = -self.volume0[:nc][unknown] * source[unknown]
        indptr, cols, vals, anchor = assemble_ppe_matrix(
            x=x_star, volume=self.volume0, n_centre=nc, offsets=offsets, indices=indices,
            row_of=row_of, h=h, norm=norm, eta2=self.eta2, rho0=rho0, full_sum=self.air_sum)
        pinned = unanchored_rows(indptr, cols, anchor)
        if pinned.size:
            pin_rows(indptr, cols, vals, rhs, pinned)
        A = sp.csr_matrix((vals, cols, indptr.astype(np.int32)), shape=(unknown.size, unknown.size))
        t0 = self.timer.add("ppe_assembly", t0)
        res = self.solver(A, rhs, x0=P.p[unknown])
        self.timer.seconds["amg_setup"] += res.setup_s
        self.timer.seconds["cg_solve"] += res.solve_s
        self.last_solve = res
        if not res.converged and self.stop_on_ppe_failure:
            raise SimulationFailed(
                "ppe_not_converged",
                f"the PPE solve did not converge: {res.iterations} iterations, relative residual "
                f"{res.residual:.3e} > ppe.tol = {self.solver.tol:g} ({unknown.size} unknowns, dt = {dt:.3e} s). "
                "Try a smaller time.cfl, a larger ppe.max_iter, or another ppe.preconditioner.")
        t0 = time.perf_counter()
        p_new = np.zeros(n)
        p_new[unknown] = res.p
        p_new[nc:] = p_new[P.wall_of[nc - nf:]]

        # 4. correction at r*, 5. move
        grad = ops.symmetric_pressure_gradient(x_star, p_new, P.mass, rho0, nf, offsets, indices, h, norm)
        u_new = u_star
        u_new[:nf] -= grad * dt
        x_new = x.copy()
        if self.POSITION_UPDATE == "average":
            x_new[:nf] += 0.5 * (u[:nf] + u_new[:nf]) * dt
        else:
            x_new[:nf] += u_new[:nf] * dt
        t0 = self.timer.add("operators", t0)

        offsets, indices = self._list_for(x_new)
        if self.shift_coeff > 0.0:
            t0 = time.perf_counter()
            x_new[:nf] += ops.fickian_shift(x_new, self.volume0, surface, nf, offsets, indices, h, norm,
                                            self.shift_coeff, self.scene.spacing, 0.1)
            offsets, indices = self._list_for(x_new)
            self.timer.add("operators", t0)

        # after-correction diagnostics at r^{t+1} (thesis eq. 4.2, 5.2, 5.3)
        t0 = time.perf_counter()
        rho_new, div_new = ops.density_and_divergence(x_new, u_new, P.mass, nc, offsets, indices, h, norm)
        inner = ~surface[:nf]
        n_inner = int(inner.sum())
        E_den = float(np.abs(rho_new[:nf][inner] - rho0).sum() / (rho0 * n_inner)) if n_inner else 0.0
        E_div = float(np.abs(div_new[:nf][inner]).sum() / n_inner) if n_inner else 0.0
        side = ops.nearest_boundary_side(x_new, nf, nc, offsets, indices, P.wall_of, P.wall_normal)
        behind = P.id[:nf][side < 0.0]
        new_cross = int((~self.crossed[behind]).sum())
        self.crossed[behind] = True
        t0 = self.timer.add("operators", t0)

        self._check_state(x_new, u_new, p_new, dt)

        # commit (only a state that passed the guards replaces the last good one)
        P.x[:nf] = x_new[:nf]
        P.u[:nf] = u_new[:nf]
        P.p[:] = p_new
        P.rho[:nc] = rho_new
        P.free_surface[:nc] = surface
        v_max = float(np.sqrt(np.max(np.einsum("ij,ij->i", u_new[:nf], u_new[:nf])))) if nf else 0.0
        return StepReport(res.iterations, res.residual, res.converged, int(unknown.size),
                          int(surface[:nf].sum()), E_den, E_div, v_max, new_cross)

    def _check_state(self, x_new, u_new, p_new, dt):
        nf = self.P.n_fluid
        for name, arr in (("position", x_new[:nf]), ("velocity", u_new[:nf]), ("pressure", p_new)):
            bad = ~np.isfinite(arr)
            if bad.any():
                rows = np.flatnonzero(bad.reshape(len(arr), -1).any(axis=1))
                raise SimulationFailed(
                    "non_finite",
                    f"{rows.size} particles have a non-finite {name} (first: particle id {int(self.P.id[rows[0]])}, "
                    f"dt = {dt:.3e} s). Try a smaller time.cfl or ppe.alpha closer to 0.")
        lo, hi = self.scene.domain_lo, self.scene.domain_hi
        out = np.flatnonzero(((x_new[:nf] < lo) | (x_new[:nf] > hi)).any(axis=1))
        if out.size:
            raise SimulationFailed(
                "left_domain",
                f"{out.size} fluid particles left the domain [{lo[0]:.3g}, {hi[0]:.3g}] x [{lo[1]:.3g}, {hi[1]:.3g}] m "
                f"(first: id {int(self.P.id[out[0]])} at {tuple(np.round(x_new[out[0]], 4))}). "
                "Particles escaping usually means a wall was crossed: try a smaller time.cfl or more boundaries.dummy_layers.")

    @property
    def wall_crossings(self) -> int:
        return int(self.crossed.sum())
