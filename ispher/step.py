"""One projection time step of the mixed-source ISPH (PHYSICS.md "Projection step", thesis 3.2-3.7).

The step does no I/O and owns no time bookkeeping: ``ISPHStep.advance(dt)`` moves
the particles by one step and returns what happened (:class:`StepReport`); the
run (:mod:`ispher.simulation`) owns time, Δt, output, probes and guards.

1. predict without pressure: ``u* = u + (g + nu lap u) dt``, ``r* = r + u* dt``;
2. at ``r*``: summation density ``rho*``, ``div u*``, position divergence, free-surface flags;
3. PPE with the mixed source (thesis eq. 4.1 / 5.1)
   ``div(grad P / rho0) = alpha (rho0 - rho*)/(rho0 dt^2) + (1 - alpha) div(u*)/dt``;
4. correct ``u = u* - (grad P / rho0) dt``; 5. move ``r = r + (u_old + u) dt / 2``
   (then, optionally, shift the particles).

Where this engine departs from the thesis as written, and why (each is a case key;
the defaults are what holds a tank at rest for alpha = 0, 0.05 and 1 and keeps a dam
break ordered; ``THESIS_AS_WRITTEN`` lists the overrides that give the thesis's scheme):

* Pressure gradient (``physics.pressure_gradient``). The symmetric form (2.26) contains
  ``2 P_a sum_b V_b grad W_ab``, zero on a perfect lattice; its stiffness under a
  background pressure is the lattice sum of the kernel Hessian, which for the cubic
  spline at h = 1.3 D0 is negative on 20 % of the Brillouin zone (most at
  k D0 ~ (0.8 pi, 0.8 pi), diagonal shear): a square lattice at rest under P is
  unstable, growth ``sqrt(2 P / rho0 * 0.026) / D0`` (16 /s at P = 2 kPa, D0 = 0.02 m,
  measured 14 /s in a closed box without gravity). The PPE cannot see these modes
  (no divergence, no density change to first order). The default is the
  kernel-gradient-corrected difference form (Bonet & Lok 1999), exact for linear
  fields on any arrangement and zero for a uniform pressure.
* Free surface (``free_surface.model``). With P = 0 on the surface particles themselves the
  surface sits D0/2 too low, the Shao-Lo Laplacian of the truncated rows below it is
  inconsistent (the row under the surface gets 404-432 Pa instead of 294 and the next
  one less: odd-even rows, a kick upwards). The default "ghost" model fills the kernel
  support missing beyond the surface with ghosts whose pressure extrapolates linearly
  to P = 0 on the surface line, D0/2 outside the surface particles (distance from
  ``rho*/rho0`` through the flat-surface kernel integral, normal from ``grad S``), in
  the PPE (a diagonal term) and in the gradient (ghost moments): a hydrostatic field is
  then an exact solution near the surface. Negative pressures are kept (no clamping
  of surface particles to P = 0 and re-solve, ``free_surface.clamp_passes = 0``): in a
  plunging breaker's collapsing air pocket, whose particles are all flagged surface,
  the on/off Dirichlet switching fed a growth from 2 to 44 m/s within 0.08 s (dam
  break, D0 = 0.006 m, from a checkpoint at 0.65 s: blow-up at 0.78 s with 2 passes,
  v_max <= 4.6 m/s to 0.80 s without). Boundary particles above the surface ("dry",
  less than half of their fluid side filled and no fluid particle within 1.2 D0) are air.
* Spray (``free_surface.spray_support``): a fluid particle with fewer than half a full support's
  neighbours within 2h (10 of 20 at h = 1.3 D0; a particle of a flat surface has 12, a
  90-degree corner 7) is flagged surface and held at P = 0, so a droplet flies
  ballistically. Without it, the PPE of a 9-particle droplet (ghosts built for a flat
  half-plane) gave it pressures of +-1.5 MPa and 40-78 m/s, and the DualSPHysics dam break
  stopped at 0.744 s (speed guard); with it that run passes its first wall impact.
* Spray time step (``free_surface.spray_cfl``): the Courant limit takes the bulk's fastest particle
  at ``time.cfl`` and the spray's at 0.5 (a ballistic particle may move D0/2 per step). The
  Robertson bore's spray at 15 m/s held Δt at 5.7e-4 s against 1.5e-3 s now; the
  DualSPHysics dam break's run-up jet is bulk (it has the wall's particles as neighbours), so
  there it gains 1.3x fewer steps only.
* Dummy pressure (``boundaries.dummy_pressure``): ``P_w + rho0 g . (x_d - x_w)``, the Neumann
  condition of a fixed wall under gravity, instead of ``P_w``.
* Hydrostatic balance of the source (``ppe.well_balanced``). At rest ``u* = g dt`` and the
  source is the divergence of the jump at the walls; with dummies kept out of the
  Laplacian the hydrostatic pressure does not solve that discrete PPE (step 1 gives
  89 % of it, the rest comes from a slow flow into the walls, 6e-3 m/s into a corner,
  that nothing stops at alpha = 0). Gravity's share of both source terms (the wall jump
  of ``g dt``, the free fall ``g dt^2`` in ``rho*``) is replaced by the discrete
  Laplacian of the hydrostatic field ``rho0 g . x`` (with the ghosts), so that the tank
  at rest is an exact discrete equilibrium (step 1: 1.005 of hydrostatic, 1e-5 m/s).
* Density source (``ppe.density_source: compression``): ``rho* < rho0`` is treated as
  expansion only where the support is complete (no free-surface particle within 2h);
  near the surface, where a deficit is mostly truncation, the divergence estimate of
  the same quantity stands in (``ppe.density_expansion``). ``full`` uses the thesis's form.
* Shifting (``shifting.constant``, ``shifting.velocity``): not in the thesis. With the non-conservative
  (corrected) gradient nothing keeps particles apart: a velocity-scaled shift (Skillen
  et al. 2013; vanishes at rest) keeps a dam break ordered, and a weak constant-rate
  shift restores particle positions at rest (alpha = 0 has no other mechanism; lattice
  shear modes next to the surface grow at ~1 /s without it). The shifting kernel has
  its own h = 0.9 D0, for which the square lattice is a stable equilibrium (at 1.3 D0
  Fickian shifting amplifies the same modes as the symmetric gradient). While the water
  is at rest (``shifting.at_rest``) the constant shift is eight times stronger: the tank at rest
  is otherwise a slowly unstable equilibrium (drift modes under the surface, 0.44 /s).
  ``shifting.velocity_memory`` (an experiment, off by default) scales the velocity-scaled shift by
  each particle's largest recent speed, which does not beat at twice a standing wave's frequency.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .engine import operators as ops
from .engine.ghosts import ghost_terms
from .engine.kernel import kernel_norm
from .engine.neighbours import build_neighbour_list, cell_order, largest_displacement
from .engine.turbulence import corrected_kernel_factors, sps_acceleration, strain_rate
from .guards import SimulationFailed, StateGuard
from .porous.interface import interface_average
from .porous.media import runtime_porous
from .ppe.assembly import assemble_ppe_matrix, pin_rows, unanchored_rows
from .particles import REMOVED
from .ppe.solver import PPESolver
from .waves import runtime_waves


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
    #: the speed the Courant limit uses: ``v_max`` without the spray, whose own limit is
    #: ``free_surface.spray_cfl``
    v_courant: float
    new_crossings: int
    wall_contacts: int = 0
    new_removed: int = 0


@dataclass
class PhaseTimer:
    seconds: dict = field(default_factory=lambda: {k: 0.0 for k in (
        "neighbours", "operators", "ppe_assembly", "amg_setup", "cg_solve")})

    def add(self, phase, t0):
        t1 = time.perf_counter()
        self.seconds[phase] = self.seconds.get(phase, 0.0) + (t1 - t0)
        return t1


def lattice_neighbours(radius: float) -> int:
    """Neighbours of a square-lattice site closer than ``radius`` (in lattice spacings)."""
    k = int(np.ceil(radius))
    i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1))
    return int(((i * i + j * j) < radius * radius).sum()) - 1


def half_plane_tables(h, norm, eta2, rho0, n=1600):
    """Kernel integrals for a particle at distance ``d`` inside a flat free surface (fluid on ``s < d``).

    Columns over ``d`` in [0, 2h]: ``S = int_{s<d} W`` (the Shepard sum, ``rho*/rho0`` at rest)
    and, over the missing half plane ``s > d``: ``a1 = int k s`` (first moment of the
    Shao-Lo Laplacian weight ``k = -2 r W'/(r^2 + eta^2)/rho0``), ``b = int (W'/r) s^2`` and
    ``bt = int (W'/r) t^2`` (normal and tangential gradient moments; ``b(0) = bt(0) = -1/2``).
    Midpoint quadrature on an n x n grid over the support, summed over ``t`` one grid row at a time
    (in the order of numpy's column sums of the whole grid, so the tables are the same bit for bit),
    which holds 4n numbers where the whole grid's arrays held 10 n^2 (about 200 MB at n = 1600).
    """
    dy = 4.0 * h / n
    c = -2.0 * h + (np.arange(n) + 0.5) * dy
    Y = c
    sums = np.zeros((4, n))  # over t, for each s: W, k s, (W'/r) s^2, (W'/r) t^2
    for X in c:  # one row of the grid: t = X, s = Y
        R = np.hypot(X, Y)
        q = R / h
        W = norm * np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
        dW = norm / h * np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
        Wr = dW / R
        K = -2.0 * R * dW / (R * R + eta2) / rho0
        sums[0] += W
        sums[1] += K * Y
        sums[2] += Wr * Y * Y
        sums[3] += Wr * X * X
    area = dy * dy
    half = c > 0
    edges = np.concatenate([[0.0], c[half] + 0.5 * dy])

    def beyond(row):  # sum over the cells with s > d, d at the cell edges of the upper half
        tail = np.cumsum(row[::-1])[::-1]
        return np.concatenate([tail[half], [0.0]])

    return {"d": edges,
            "S": 1.0 - beyond(sums[0] * area),
            "a1": beyond(sums[1] * area),
            "b": beyond(sums[2] * area),
            "bt": beyond(sums[3] * area)}


#: the arguments of the pressure gradient for "no porous interface" (see ``ISPHStep._gradient``)
NO_JUMP = (np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2)))

#: the ``--set`` overrides that give the scheme as the thesis writes it (docs/method.md)
THESIS_AS_WRITTEN = ("physics.pressure_gradient=symmetric", "free_surface.model=dirichlet",
                     "boundaries.dummy_pressure=wall", "ppe.density_expansion=never", "ppe.well_balanced=false",
                     "shifting.constant=0", "shifting.at_rest=0", "shifting.velocity=0")


class ISPHStep:
    """The numerics of one step, configured once from the case.

    The case selects the discretisation (``physics.pressure_gradient``, ``free_surface.model`` /
    ``clamp_passes`` / ``spray_support`` / ``spray_cfl``, ``boundaries.dummy_pressure``,
    ``ppe.density_expansion`` / ``well_balanced``, ``shifting.*``, ``porous.interface.gradient``); the
    defaults hold a tank at rest for alpha = 0, 0.05 and 1 (PHYSICS.md acceptance) and keep a dam
    break ordered. The thesis as written is :data:`THESIS_AS_WRITTEN` (its square lattice at rest is
    unstable: see the module docstring). The class attributes left are internal constants, read when
    a step is constructed.
    """

    #: Verlet skin of the neighbour list, in D0; one list serves r, r* and r_new.
    SKIN = 0.3
    #: re-sort fluid particles by cell every this many list rebuilds
    RESORT_EVERY = 20
    #: ghost model: Dirichlet (P = 0) below this distance to the surface, in h
    GHOST_DMIN = 0.05
    #: ghost model: taper the ghosts off between these Shepard sums (the second row under a
    #: flat surface has 0.990; near 1 the distance d(S) is ill-posed)
    GHOST_S0 = 0.990
    GHOST_S1 = 0.9995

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
        self.turbulence = case.physics.turbulence  # SPS (thesis 3.7); None: off
        self.nu_t_max = 0.0  # largest eddy viscosity of the last step (the run's viscous dt limit)
        self.no_slip = bool(case.boundaries.no_slip)
        self.alpha = float(case.ppe.alpha)
        self.cfl = float(case.time.cfl)
        self.compression_only = case.ppe.density_source == "compression"
        self.beta = case.free_surface.beta
        self.div_r_min = case.free_surface.div_r
        self.skin = self.SKIN * scene.spacing
        self.cutoff = 2.0 * self.h + self.skin
        self.stop_on_ppe_failure = case.ppe.on_failure == "stop"
        self.guard = StateGuard.from_case(case, scene)
        self.contact_distance = case.boundaries.contact_distance * scene.spacing
        self.wall_normal2 = particles.wall_normal if particles.wall_normal2 is None else particles.wall_normal2
        self.wall_contacts = 0
        self.solver = PPESolver(tol=case.ppe.tol, max_iter=case.ppe.max_iter,
                                preconditioner=case.ppe.preconditioner, reuse_steps=case.ppe.amg_reuse_steps,
                                rebuild_ratio=case.ppe.amg_rebuild_ratio, smoother=case.ppe.smoother)
        self.timer = PhaseTimer()
        # the discretisation (case keys; the module docstring says why each default departs from the thesis)
        self.gradient_form = case.physics.pressure_gradient
        self.surface_model = case.free_surface.model  # "ghost" needs the renormalised gradient (a case check)
        self.dummy_pressure = case.boundaries.dummy_pressure
        self.density_expansion = case.ppe.density_expansion
        self.well_balanced = case.ppe.well_balanced
        self.clamp_passes = case.free_surface.clamp_passes if self.surface_model == "ghost" else 0
        self.spray_cfl = case.free_surface.spray_cfl
        self.interface_gradient = case.porous.interface.gradient if case.porous is not None else "across"
        sh = self.shifting = case.shifting
        # constant-rate shift D = constant hs^2 per step: its rate per unit time grows as 1/dt, and the
        # margin is small: a solitary wave (H/h = 0.275, D0 = h/10) breaks up at dt 0.71 of the
        # automatic step (1.4 times the rate; 0.84 is fine), while the Hu & Kashiwagi dam break at
        # D0 = 0.004 m blows up at 0.89 s when the rate is held per unit time instead (docs/stability.md)
        self.shift = float(sh.constant)
        # the clump shift, alpha = 0 only: without it the Hu & Kashiwagi dam break at D0 = 0.004 m and
        # alpha = 0 blew up at 0.80 s in a clump at 0.48-0.65 D0 spacing whose pressure swung to -2.4 MPa.
        # Not for alpha > 0: wave runs at alpha = 0.05 have up to 5 % of their particles that close, and
        # their crest height is sensitive to the shift (docs/stability.md, "Time step")
        self.shift_clump = float(sh.clump) if self.alpha == 0.0 else 0.0
        # the rest shift: the tank at rest is a linearly unstable equilibrium (drift modes in the rows
        # under the surface grow at 0.44 /s with the constant shift alone, 0.02 /s with both), but a flow
        # does not take a larger shift (1.4 times the constant one breaks a solitary wave up; a gate on
        # each particle's own speed fed a sloshing wave at +0.067 /s against +0.022 /s). At
        # rest_speed = 0.002 the tank's own creep (0.02 /s) reached the gate at 33 s and ran away
        self.shift_rest = float(sh.at_rest)
        g_abs = case.fluid.gravity_scale
        self.shift_rest_speed = float(sh.rest_speed) * np.sqrt(g_abs * scene.fluid_height)
        self.shift_rest_memory = float(sh.rest_memory) * np.sqrt(scene.fluid_height / g_abs)
        self.shift_velocity = float(sh.velocity)
        # the velocity-scaled shift's speed with a memory (shifting.velocity_memory): each particle's
        # largest recent speed, indexed by particle id; None: its present speed. With the present speed the
        # sloshing tank's mode grows at 0.019-0.043 /s (three runs), where the linearised step damps it at
        # 0.037 /s; with a 1 s memory it decays at -0.011 to +0.037 /s (docs/stability.md, "A shift with a memory")
        u0 = particles.u[:particles.n_fluid]
        speed0 = np.sqrt(np.einsum("ij,ij->i", u0, u0))
        self.shift_speed_memory = float(sh.velocity_memory) * np.sqrt(scene.fluid_height / g_abs)
        self.shift_speed = None
        if self.shift_speed_memory > 0.0 and self.shift_velocity > 0.0 and sh.velocity_scale == "speed":
            self.shift_speed = np.zeros(int(particles.id.max(initial=0)) + 1)
            self.shift_speed[particles.id[:particles.n_fluid]] = speed0
        self._shift_speed_next = None  # the fluid rows' remembered speeds, committed with the step
        #: the largest fluid speed with a memory (the rest shift's gate), m/s
        self.rest_speed = float(np.max(speed0, initial=0.0))
        self.spray_neighbours = case.free_surface.spray_support * lattice_neighbours(2.0 * self.h / scene.spacing)
        self.hs = sh.kernel_h * scene.spacing
        self.norm_s = kernel_norm(self.hs)
        self.tab = half_plane_tables(self.h, self.norm, self.eta2, self.rho0)
        self.crossed = np.zeros(particles.n, bool)  # indexed by particle id
        self.volume0 = particles.mass / self.rho0
        self._x_ref = None
        self._nlist = None
        self._rebuilds = 0
        self.last_solve = None
        #: the step's final PPE ``(A, rhs)``, kept only when ``keep_last_system`` (tools/bench.py re-solves it
        #: fresh); otherwise the matrix goes as soon as it is solved, before the step's last neighbour builds
        self.last_system = None
        self.keep_last_system = False
        # waves (issue 4): paddle motion, accelerating-wall dummies, absorbing zones; None without them
        self.waves = runtime_waves(case, particles, scene)
        # porous zones (issue 5, thesis chapter 6): porosity, implicit drag, interface zone; None without
        self.porous = runtime_porous(case, scene)
        if self.porous is not None and self.porous.storage:
            self.volume0 = self.mixture_mass(particles.x) / self.rho0  # medium volumes (porous.storage)

    # -- neighbour list ---------------------------------------------------
    def _list_for(self, x):
        """A neighbour list valid at positions ``x`` (rebuilt when a particle moved > skin/2)."""
        t0 = time.perf_counter()
        nf = self.P.n_fluid
        if self._nlist is not None:
            disp = largest_displacement(x[:nf], self._x_ref[:nf])
            if self.waves is not None and self.waves.moving.size:  # a moving wall
                mv = self.waves.moving
                disp = max(disp, largest_displacement(x[mv], self._x_ref[mv]))
            if disp <= 0.5 * self.skin:
                return self._nlist
        self._nlist = build_neighbour_list(x, self.P.n_centre, self.cutoff)
        self._x_ref = x.copy()
        self._rebuilds += 1
        self.timer.add("neighbours", t0)
        return self._nlist

    def resume_state(self) -> dict:
        """What a checkpoint needs to rebuild the neighbour list and the reused PPE hierarchy
        exactly as they stand, so that a resumed run sums over neighbours in the same order,
        preconditions with the same hierarchy and repeats the uninterrupted run."""
        x_ref = self._x_ref if self._nlist is not None else np.zeros((0, 2))
        memory = {"shift_speed": self.shift_speed} if self.shift_speed is not None else {}
        return {"x_ref": x_ref, "rebuilds": self._rebuilds, "rest_speed": self.rest_speed, **memory,
                **self.solver.reuse_state(), **(self.waves.resume_state() if self.waves is not None else {})}

    def restore_resume_state(self, state) -> None:
        x_ref = np.asarray(state["x_ref"], float)
        self._rebuilds = int(state["rebuilds"])
        if "rest_speed" in state:
            self.rest_speed = float(state["rest_speed"])
        if self.shift_speed is not None and "shift_speed" in state:
            self.shift_speed[...] = state["shift_speed"]
        self._nlist = build_neighbour_list(x_ref, self.P.n_centre, self.cutoff) if x_ref.size else None
        self._x_ref = x_ref.copy() if x_ref.size else None
        if "ppe_counters" in state:
            self.solver.restore_reuse_state(state)
        if self.waves is not None:
            self.waves.restore_resume_state(state)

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
        porous = self.porous
        if porous is not None:
            # porosity n, drag rate D and PPE coefficient c = n / (1 + dt D) at r^t (thesis 6.4, 6.7)
            porosity, drag, coef = porous.state(x, u, nf, nc, dt)
            jump = None
            if self.interface_gradient == "jump":  # the kink of P at an interface, for the gradient
                jump = porous.pressure_jump(x, u, drag, porosity, nf, 2.0 * h + 2.0 * self.skin, rho0)
            acc = porosity[:nf, None] * self.g
        else:
            coef = jump = None
            acc = np.broadcast_to(self.g, (nf, 2)).copy()
        # storage porosity (porous.storage): particles move at the pore velocity u / n, and one in a zone
        # stands for the medium volume m / (n rho0) ("mixture mass" m / n in every kernel sum)
        storage = porous is not None and porous.storage
        mass, pore = P.mass, None
        if storage:
            porosity_now = porous.storage_porosity(x, nf, nc)
            pore = (1.0 / porosity_now[:nf])[:, None]  # u -> the particles' (pore) velocity
            mass = self.mixture_mass(porosity=porosity_now)
        if self.viscous:
            acc += ops.laminar_viscosity(x, u, P.rho, mass, nf, nc, offsets, indices, h, norm,
                                         self.nu, self.eta2, self.no_slip)
        if self.turbulence:
            sps = self.turbulence
            # the neighbours the SPS terms see: fluid and walls (no-slip), or the fluid only
            n_sps = nc if sps.wall_strain == "no_slip" else nf
            acc_sps, self.nu_t_max = sps_acceleration(x, u, self.volume0, nf, n_sps, offsets, indices, h, norm, sps.cs,
                                                      sps.ci, sps.mixing_length_ratio * self.scene.spacing)
            acc += acc_sps
        removed = (P.kind[:nf] == REMOVED) if self.guard.remove_escaped else None
        if removed is not None and removed.any():
            acc[removed] = 0.0  # parked out of the flow: at rest
        u_star = u.copy()
        u_star[:nf] += acc * dt
        if porous is not None:  # Darcy-Forchheimer drag, implicit: u* = (u + dt a) / (1 + dt D)
            u_star[:nf] /= (1.0 + dt * drag)[:, None]
        x_star = x.copy()
        x_star[:nf] += (u_star[:nf] if pore is None else u_star[:nf] * pore) * dt
        if storage:  # the kernel sums at r* see each particle's medium volume there
            porosity_star = porous.storage_porosity(x_star, nf, nc)
            mass = self.mixture_mass(porosity=porosity_star)
            self.volume0[:nc] = mass[:nc] / rho0  # the reference volumes of this step's operators
        t0 = self.timer.add("operators", t0)

        # 2. intermediate density, divergences and free surface at r*
        offsets, indices = self._list_for(x_star)
        t0 = time.perf_counter()
        g_share = self.g if coef is None else coef[:nf, None] * self.g  # gravity's share of u* / dt
        fall = None
        if self.well_balanced and self.alpha > 0.0:
            # the density term's hydrostatic balance (below) needs rho at r^t + u dt, without and with
            # this step's free fall g dt^2: the same pass as rho*
            x_now = x.copy()
            x_now[:nf] += (u[:nf] if pore is None else u[:nf] * pore) * dt
            x_fall = x_now.copy()
            x_fall[:nf] += (g_share if pore is None else g_share * pore) * dt * dt
            rho_star, rho_now, rho_fall = ops.summation_density_triple(x_star, x_now, x_fall, mass, nc, offsets,
                                                                       indices, h, norm)
            fall = (rho_now - rho_fall) / (rho0 * dt * dt)
            if storage:
                fall *= porosity_star  # as s_rho below
        else:
            rho_star = ops.summation_density(x_star, mass, nc, offsets, indices, h, norm)
        volume = self.volume0.copy()
        volume[:nf] = mass[:nf] / rho_star[:nf]
        skip = self._dry_boundary(x_star, offsets, indices)
        # the velocity divergence over the wet neighbours, in the surface model's pass; with gravity's
        # share of u* (for the hydrostatic balance, below) as its second field; and the position
        # divergence of the surface test over all neighbours, with the volumes at r*
        u_g = u_star
        if self.well_balanced:
            u_g = np.zeros((n, 2))
            u_g[:nf] = g_share
        support, grad_support, count, div_u, div_g, div_r = ops.wet_support_and_divergence(
            x_star, u_star, u_g, rho_star, mass, self.volume0, volume, skip, nc, offsets, indices, h, norm)
        surface = rho_star < self.beta * rho0
        surface[:nf] |= div_r[:nf] < self.div_r_min
        sf = self._surface_model(x_star, offsets, indices, surface, skip, support, grad_support, count,
                                 porosity_star[:nf] if storage else None)
        if coef is not None:
            sf["extra_diag"] *= coef  # the ghost terms of row a belong to div(c grad P): c_a
        t0 = self.timer.add("operators", t0)

        # 3. PPE: M p = -V source on the fluid and wet wall particles that are not Dirichlet
        self.last_system = None  # the last step's matrix goes before this one's is built (memory peak)
        dirichlet = sf["dirichlet"].copy()
        # the matrix does not depend on the source; its pass also gives the hydrostatic field's Laplacian
        p_hyd = rho0 * (x_star[:nc] @ self.g) if self.well_balanced else None
        active, system = self._assemble(x_star, dirichlet, sf, offsets, indices, coef, p_hyd)
        s_div = div_u / dt
        s_rho = (rho0 - rho_star) / (rho0 * dt * dt)
        if storage:
            # the correction moves a particle by -c grad P dt^2 / (n rho): rho* recovers rho0 when
            # div(c grad P) / rho = n (rho0 - rho*) / (rho0 dt^2) (docs/porous.md "Storage porosity")
            s_rho *= porosity_star
        if self.well_balanced:
            # gravity's share of each source term replaced by the discrete hydrostatic balance
            bal_div, hyd, off = self._balance(system[4], div_g, sf)
            s_div -= bal_div
            if fall is not None:
                # rho* includes the free fall g dt^2 of this step
                fall[off] = 0.0
                s_rho -= fall - hyd
        if self.compression_only:
            if self.density_expansion == "full_support":
                cut = (sf["near"] | skip[:nc]) & (s_rho > 0.0)
                s_rho[cut] = s_div[cut]
            else:
                np.minimum(s_rho, 0.0, out=s_rho)
        source = self.alpha * s_rho + (1.0 - self.alpha) * s_div
        passes = self.clamp_passes
        for attempt in range(passes + 1):
            if attempt > 0:
                active, system = self._assemble(x_star, dirichlet, sf, offsets, indices, coef)
            indptr, cols, vals, anchor = system[:4]
            rhs = np.where(active, -self.volume0[:nc] * source, 0.0)
            pinned = unanchored_rows(indptr, cols, anchor)
            if pinned.size:
                pin_rows(indptr, cols, vals, rhs, pinned)
            A = sp.csr_matrix((vals, cols, indptr.astype(np.int32)), shape=(nc, nc))
            t0 = self.timer.add("ppe_assembly", t0)
            res = self.solver(A, rhs, x0=np.where(active, P.p[:nc], 0.0), same_step=attempt > 0)
            self.timer.seconds["amg_setup"] += res.setup_s
            self.timer.seconds["cg_solve"] += res.solve_s
            t0 = time.perf_counter()
            if attempt == passes:
                break
            # a free surface cannot pull: surface particles with P < 0 become Dirichlet, solve again
            neg = np.flatnonzero((res.p < 0.0) & surface[:nc] & active)
            if neg.size == 0:
                break
            dirichlet[neg] = True
        self.last_solve = res
        if self.keep_last_system:
            self.last_system = (A, rhs)
        del A, system, indptr, cols, vals, anchor  # the matrix's memory is free for the rest of the step
        if not res.converged and self.stop_on_ppe_failure:
            raise SimulationFailed(
                "ppe_not_converged",
                f"the PPE solve did not converge: {res.iterations} iterations, relative residual "
                f"{res.residual:.3e} > ppe.tol = {self.solver.tol:g} ({int(active.sum())} unknowns, dt = {dt:.3e} s). "
                "Try a smaller time.cfl, a larger ppe.max_iter, or another ppe.preconditioner.")
        p_new = np.zeros(n)
        p_new[:nc] = np.where(active, res.p, 0.0)
        if porous is not None and porous.averaging is not None:
            # interface zone: kernel average over interface-zone neighbours only (thesis 6.4)
            zone = porous.interface_zone(x_star, nc) & ~skip[:nc]
            if zone.any():
                p_new[:nc] = interface_average(x_star, p_new, self.volume0, zone, ~active, nc, offsets, indices,
                                               h, norm, porous.averaging)
        self._dummy_pressure(p_new, x)

        # 4. correction at r*, 5. move
        grad = self._gradient(x_star, p_new, offsets, indices, sf, jump, mass)
        u_new = u_star
        if porous is not None:
            grad *= coef[:nf, None]  # -(n / rho) grad P with the implicit drag: c = n / (1 + dt D)
        u_new[:nf] -= grad * dt
        if self.waves is not None:
            self.waves.after_correction(x_star, u_new, dt)  # absorbing zones
        x_new = x.copy()
        u_move = 0.5 * (u[:nf] + u_new[:nf])
        x_new[:nf] += (u_move if pore is None else u_move * pore) * dt
        t0 = self.timer.add("operators", t0)

        escaped = self.guard.check_state(x=x_new[:nf], u=u_new[:nf], p=p_new, ids=P.id[:nf], dt=dt,
                                         removed=removed)
        if escaped.size:
            self.park(x_new, u_new, escaped, removed)
            removed = removed.copy()
            removed[escaped] = True
        offsets, indices = self._list_for(x_new)
        if self.shift > 0.0 or self.shift_rest > 0.0 or self.shift_velocity > 0.0:
            t0 = time.perf_counter()
            x_new[:nf] += self._shift(x_new, u_new, dt, offsets, indices, sf, surface[:nf])
            offsets, indices = self._list_for(x_new)
            self.timer.add("operators", t0)

        n_contact = 0
        if self.contact_distance > 0.0:
            hit = ops.wall_contact(x_new, u_new, nf, offsets, indices, P.wall_of, P.wall_normal, self.wall_normal2,
                                   0.5 * self.scene.wall_spacing, self.contact_distance)
            n_contact = int(hit.sum())
            if n_contact:
                offsets, indices = self._list_for(x_new)

        # after-correction diagnostics at r^{t+1} (thesis eq. 4.2, 5.2, 5.3)
        t0 = time.perf_counter()
        if storage:
            mass = self.mixture_mass(x_new)
        rho_new, div_new, side = ops.density_divergence_and_wall_side(x_new, u_new, mass, nf, nc, offsets, indices, h,
                                                                      norm, P.wall_of, P.wall_normal,
                                                                      self.wall_normal2)
        inner = ~surface[:nf]
        n_inner = int(inner.sum())
        E_den = float(np.abs(rho_new[:nf][inner] - rho0).sum() / (rho0 * n_inner)) if n_inner else 0.0
        E_div = float(np.abs(div_new[:nf][inner]).sum() / n_inner) if n_inner else 0.0
        crossing = np.flatnonzero((side < 0.0) & ~self.crossed[P.id[:nf]])  # fluid rows, newly behind a wall
        t0 = self.timer.add("operators", t0)

        self.guard.check(x=x_new[:nf], u=u_new[:nf], p=p_new, ids=P.id[:nf], dt=dt, crossing=crossing,
                         removed=removed)
        self.crossed[P.id[:nf][crossing]] = True
        new_cross = int(crossing.size)

        # commit (only a state that passed the guards replaces the last good one)
        P.x[:nf] = x_new[:nf]
        P.u[:nf] = u_new[:nf]
        P.p[:] = p_new
        P.rho[:nc] = rho_new
        P.free_surface[:nc] = surface
        P.kind[escaped] = REMOVED
        self.wall_contacts += n_contact
        if self._shift_speed_next is not None:
            self.shift_speed[P.id[:nf]] = self._shift_speed_next
            self._shift_speed_next = None
        speed2 = np.einsum("ij,ij->i", u_new[:nf], u_new[:nf])
        if storage:  # the Courant number of the particles' own (pore) speed
            speed2 *= pore[:, 0] ** 2
        v_max = float(np.sqrt(np.max(speed2))) if nf else 0.0
        v_courant = v_max
        spray = sf["spray"][:nf]
        if self.spray_cfl > self.cfl and spray.any() and not spray.all():
            # ballistic spray need not hold the bulk's Courant number: its own is free_surface.spray_cfl
            v_courant = max(float(np.sqrt(np.max(speed2[~spray]))),
                            float(np.sqrt(np.max(speed2[spray]))) * self.cfl / self.spray_cfl)
        return StepReport(res.iterations, res.residual, res.converged, int(active.sum()),
                          int(surface[:nf].sum()), E_den, E_div, v_max, v_courant, new_cross, n_contact,
                          int(escaped.size))

    # -- pieces of the step -----------------------------------------------
    #: parked particles sit this many smoothing lengths apart (no two are neighbours)
    PARK_PITCH = 3.0
    PARK_ROW = 32

    def park(self, x, u, rows, removed):
        """Take fluid ``rows`` out of the flow (``guards.escaped: remove``): at rest, each on its own
        place of a grid 1 m below and left of the domain box, ``PARK_PITCH`` h apart, so that they
        have no neighbours (no pressure, no shift, no effect on any probe) and keep their rows."""
        k = int(removed.sum()) + np.arange(rows.size)
        pitch = self.PARK_PITCH * self.h
        lo = self.guard.lo
        x[rows, 0] = lo[0] - 1.0 - pitch * (k % self.PARK_ROW)
        x[rows, 1] = lo[1] - 1.0 - pitch * (k // self.PARK_ROW)
        u[rows] = 0.0

    @property
    def particles_removed(self) -> int:
        return int((self.P.kind[:self.P.n_fluid] == REMOVED).sum())

    def _dry_boundary(self, x, offsets, indices):
        """``skip``, per particle: the dry boundary particles at ``x``, which stand for air (ghost model only).

        A wall particle is dry when under half of its fluid side holds fluid and no fluid particle is
        close; its dummy particles follow it.
        """
        P = self.P
        nf, nc, n = P.n_fluid, P.n_centre, P.n
        skip = np.zeros(n, np.bool_)
        if self.surface_model == "ghost":
            s_f, s_b = ops.fluid_boundary_sums(x, self.volume0, nf, nc, offsets, indices, self.h, self.norm,
                                               nf)  # walls only
            fluid = np.zeros(nc, np.bool_)
            fluid[:nf] = True
            touch = ops.near_flagged(x, fluid, nf, nc, offsets, indices, 1.2 * self.scene.spacing)
            dry = (s_f[nf:] < 0.5 * np.maximum(1.0 - s_b[nf:], 1e-12)) & ~touch[nf:]
            skip[nf:nc] = dry
            skip[nc:] = dry[P.wall_of[nc - nf:] - nf]
        return skip

    def _surface_model(self, x, offsets, indices, surface, skip, S, gs, count, porosity=None):
        """Dirichlet rows, ghost terms and surface normals at ``x``, given the dry boundary particles
        ``skip`` (:meth:`_dry_boundary`) and the support present around each centre (``S``, ``gs`` =
        grad S and the neighbour ``count``: :func:`~ispher.engine.operators.wet_support_and_divergence`).
        ``porosity``: the fluid particles' porosity of storage (``porous.storage``), whose pore water has
        n times a full support's neighbours (the spray test expects that many), or None.

        Ghost model: a centre with Shepard sum ``S < 1`` near a flagged surface is taken to
        sit at the distance ``d`` inside a flat surface with that ``S`` (table
        :func:`half_plane_tables`), outward normal ``n = -grad S / |grad S|``. The support
        beyond the surface is filled with ghosts ``P_g = P_a (1 - s_g / d)`` (P = 0 on the
        surface line): in the PPE row that adds ``V_a a1(d) / d`` to the diagonal; in the
        corrected gradient the ghost moments ``T_g = -(b n n^T + bt t t^T)`` and
        ``r_g = b n / d`` (multiplied by ``P_a``). The ghosts are tapered off for
        ``S`` between ``GHOST_S0`` and ``GHOST_S1`` (complete support) and replaced by
        P = 0 below ``d = GHOST_DMIN h``.
        """
        P = self.P
        nf, nc = P.n_fluid, P.n_centre
        h = self.h
        spray = np.zeros(nc, np.bool_)
        if self.spray_neighbours > 0:
            spray[:nf] = count[:nf] < (self.spray_neighbours if porosity is None else self.spray_neighbours * porosity)
            surface |= spray  # in place: the step's surface flags
        near = ops.near_flagged(x, surface, nf, nc, offsets, indices, 2.0 * h)
        if self.surface_model == "dirichlet":
            nrm = -gs / np.maximum(np.linalg.norm(gs, axis=1), 1e-300)[:, None]
            return {"skip": skip, "extra_diag": np.zeros(nc), "t_ghost": np.zeros((nf, 3)),
                    "r_ghost": np.zeros((nf, 2)), "near": near, "nrm": nrm, "spray": spray,
                    "dirichlet": surface.copy()}
        tab = self.tab
        nrm, d, dirichlet, extra_diag, t_ghost, r_ghost = ghost_terms(
            S, gs, near, skip, spray, self.volume0, nf, tab["S"], tab["d"], tab["a1"], tab["b"], tab["bt"],
            self.GHOST_DMIN * h, self.GHOST_S0, self.GHOST_S1)
        return {"skip": skip, "extra_diag": extra_diag, "t_ghost": t_ghost, "r_ghost": r_ghost, "near": near,
                "nrm": nrm, "spray": spray, "dirichlet": dirichlet, "d": d}

    def _assemble(self, x, dirichlet, sf, offsets, indices, coef, laplacian_of=None):
        """The PPE matrix at ``x``, one row per centre (a fixed layout, so the multigrid hierarchy can be
        reused): Dirichlet and dry rows are identity rows (with a zero right-hand side). Returns the
        unknowns' mask and :func:`~ispher.ppe.assembly.assemble_ppe_matrix`'s arrays (with the pair
        Laplacian of ``laplacian_of`` when given)."""
        nc = self.P.n_centre
        active = ~dirichlet & ~sf["skip"][:nc]
        row_of = np.where(active, np.arange(nc), -1)
        system = assemble_ppe_matrix(x=x, volume=self.volume0, n_centre=nc, offsets=offsets, indices=indices,
                                     row_of=row_of, h=self.h, norm=self.norm, eta2=self.eta2, rho0=self.rho0,
                                     extra_diag=sf["extra_diag"], skip=sf["skip"], full=True, coef=coef,
                                     laplacian_of=laplacian_of)
        return active, system

    def _balance(self, lap, div_g, sf):
        """Hydrostatic balance of the PPE source, per centre (1/s^2).

        At rest ``u* = g dt`` and the source is the divergence ``D(g)`` of the wall jump; the
        hydrostatic pressure ``P_g = rho0 g . x`` satisfies the discrete PPE only if
        ``L(P_g) = D(g)``, which the Shao-Lo Laplacian without dummies and the wall jump do
        not (the first step gives 89 % of hydrostatic, the rest is made up by a slow flow
        into the walls that nothing stops at alpha = 0). Returns ``bal = D(g) - hyd`` with
        ``hyd = -M_pairs P_g / V`` (``M P = -V source``; ghosts included), so that
        ``source - bal`` has ``P_g`` as its solution at rest: gravity's share of the source is
        replaced by its discrete hydrostatic pressure; and the rows left alone (Dirichlet, dry,
        and under a Dirichlet surface the truncated rows, where no consistent balance exists).
        In porous zones (``coef``, c = n / (1 + dt D)) gravity's share of u* is ``c g dt`` and the
        operator is ``div(c grad P)``: both carry c, and hydrostatic pressure stays the solution.
        ``lap`` is the pair Laplacian ``M_pairs P_g`` on the unknowns' rows (from the assembly's pass,
        :meth:`_assemble`); ``div_g`` is ``D(g)``, the wet velocity divergence of gravity's share of u*
        (computed in the same pass as u*'s own, :func:`~ispher.engine.operators.wet_support_and_divergence`).
        """
        nc = self.P.n_centre
        off = sf["dirichlet"] | sf["skip"][:nc]
        if self.surface_model == "ghost":
            # ghosts: hydrostatic pressure at depth d under the surface, P_h = rho0 (-g . n) d
            lap = lap + sf["extra_diag"] * self.rho0 * np.maximum(-(sf["nrm"] @ self.g), 0.0) * sf["d"]
        else:
            off = off | sf["near"]  # truncated rows under a Dirichlet surface: no consistent balance
        hyd = -lap / self.volume0[:nc]
        bal = div_g - hyd
        bal[off] = 0.0
        hyd[off] = 0.0
        return bal, hyd, off

    def _gradient(self, x, p, offsets, indices, sf, jump=None, mass=None):
        """``grad P / rho0`` of the fluid particles (``p`` with the dummy pressures set; ``jump``:
        ``(medium, rel, K)`` of :meth:`~ispher.porous.media.PorousMedia.pressure_jump`, the kink of P
        at a porous interface, or None; ``mass``: the masses of the kernel sums, default the particles')."""
        nf, h, norm, rho0 = self.P.n_fluid, self.h, self.norm, self.rho0
        if self.gradient_form == "renormalised":
            return ops.renormalised_pressure_gradient(x, p, self.volume0, sf["skip"], rho0, nf, offsets, indices,
                                                      h, norm, sf["t_ghost"], sf["r_ghost"],
                                                      *(NO_JUMP if jump is None else jump))
        return ops.symmetric_pressure_gradient(x, p, self.P.mass if mass is None else mass, rho0, nf, offsets, indices,
                                               h, norm)

    def mixture_mass(self, x=None, porosity=None):
        """The masses of the kernel sums: the particles', or with storage porosity (``porous.storage``)
        ``m / n``, ``n`` the porosity of where each centre is (``porosity``, or found at ``x``): a particle
        in a zone then stands for the medium volume ``m / (n rho0)``."""
        P = self.P
        if self.porous is None or not self.porous.storage:
            return P.mass
        if porosity is None:
            porosity = self.porous.storage_porosity(x, P.n_fluid, P.n_centre)
        mass = P.mass.copy()
        mass[:P.n_centre] /= porosity
        return mass

    def _dummy_pressure(self, p, x):
        """Dummy pressures from their wall particle's (plus the hydrostatic offset by default)."""
        P = self.P
        nc = P.n_centre
        wo = P.wall_of[nc - P.n_fluid:]
        p[nc:] = p[wo]
        if self.dummy_pressure == "hydrostatic":
            # Neumann condition of a fixed wall under gravity: dP/dn = rho0 g . n
            p[nc:] += self.rho0 * ((x[nc:] - x[wo]) @ self.g)
        if self.waves is not None:
            self.waves.dummy_pressure(p, x)  # an accelerating wall: - rho0 a . (x_d - x_w)

    def _shift(self, x, u, dt, offsets, indices, sf, surface):
        """Shifting displacement of the fluid particles at ``x`` (see the class attributes)."""
        nf = self.P.n_fluid
        near = sf["near"][:nf]
        cap = 0.05 * self.scene.spacing
        dr = np.zeros((nf, 2))
        # surface particles shift along the surface only (their truncated support gives a spurious
        # outward grad C); the shifting kernel's support (1.8 D0) is complete from the second row on
        tang = surface if self.shifting.near_surface == "surface_tangential" else near  # "near_tangential", "off"
        vtang = surface if self.shifting.velocity_near_surface == "surface_tangential" else near
        parts = []  # (coefficient, tangential mask) of each shift; one concentration gradient serves both
        speed = np.sqrt(np.einsum("ij,ij->i", u[:nf], u[:nf]))  # the rest gate's and the velocity-scaled shift's
        if self.shift > 0.0 or self.shift_rest > 0.0:
            c = np.full(nf, self.shift)
            if self.shift_rest > 0.0:
                c += self.shift_rest * self._rest_gate(speed, dt)
            if self.shift_clump > 0.0:
                # particles closer than shifting.clump_distance D0 to a fluid neighbour: a clump that
                # nothing else separates at alpha = 0 (no density term)
                close = ops.nearest_fluid_distance(x, nf, offsets, indices) < self.shifting.clump_distance * self.scene.spacing
                c[close] = np.maximum(c[close], self.shift_clump)
            if self.shifting.near_surface == "off":
                c[near] = 0.0
            parts.append((c, tang))
        if self.shift_velocity > 0.0:
            if self.shifting.velocity_scale == "strain":
                c = self.shift_velocity * self._strain_rate(x, u, offsets, indices) * dt
            elif self.shift_speed is not None:
                remembered = np.maximum(speed, self.shift_speed[self.P.id[:nf]] * np.exp(-dt / self.shift_speed_memory))
                self._shift_speed_next = remembered
                c = self.shift_velocity * remembered * dt / self.hs
            else:
                c = self.shift_velocity * speed * dt / self.hs
            if self.shifting.velocity_near_surface == "off":
                c[near] = 0.0
            parts.append((np.ascontiguousarray(c, dtype=np.float64), vtang))
        if parts:
            active = np.zeros(nf, np.bool_)
            for c, _ in parts:
                active |= c > 0.0
            grad = ops.concentration_gradient(x, self.volume0, sf["skip"], active, nf, offsets, indices, self.hs,
                                              self.norm_s)
            for c, mask in parts:
                dr += ops.shift_from_gradient(grad, sf["nrm"], mask, self.hs, c, cap)
        return dr

    def _rest_gate(self, speed, dt):
        """The rest shift's gate, 1 at rest and 0 in a flow: ``(1 - s^2/u_g^2)^2`` of the remembered
        largest speed ``s``, updated here with this step's fluid ``speed`` (|u| of each particle; smooth
        in u about rest)."""
        v_max = float(np.max(speed, initial=0.0))
        self.rest_speed = max(v_max, self.rest_speed * np.exp(-dt / self.shift_rest_memory))
        if self.shift_rest_speed <= 0.0:
            return 0.0
        return max(0.0, 1.0 - (self.rest_speed / self.shift_rest_speed) ** 2) ** 2

    def _strain_rate(self, x, u, offsets, indices):
        """``|S| = sqrt(2 S_ij S_ij)`` (1/s) of the fluid particles, by the corrected gradient over
        fluid and wall particles (the SPS operator of thesis 3.7)."""
        nf, nc = self.P.n_fluid, self.P.n_centre
        factors = corrected_kernel_factors(x, self.volume0, nc, offsets, indices, self.h, self.norm)
        return strain_rate(x, u, self.volume0, factors, nf, nc, offsets, indices, self.h, self.norm)[1]

    @property
    def wall_crossings(self) -> int:
        return int(self.crossed.sum())
