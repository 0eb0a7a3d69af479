"""Linear stability of the time step about a state: is a tank at rest an unstable equilibrium?

A still tank that starts to move after seconds (docs/stability.md, "Hydrostatic tank") is
a linear instability of the discrete step: some small perturbation of the particles'
positions or velocities is amplified by every step. Waiting for it in a 20 s run costs
minutes per variant; the step's Jacobian shows it in seconds.

:func:`step_jacobian` differentiates one step ``(x, u) -> (x', u')`` of the fluid particles
(:meth:`ispher.step.ISPHStep.advance` at a fixed Δt) by central finite differences, one
column per coordinate; the step is restored to the same state before every evaluation (same
neighbour list, same warm start), and the PPE is solved to round-off so that the differences
are the step's and not the solver's. :func:`stability_modes` takes the eigenvalues ``λ`` of
that matrix: a mode grows at ``ln|λ| / Δt`` per second (positive: unstable) and oscillates at
``arg λ / (2 π Δt)`` Hz. For each leading mode it reports where it sits: the share of its
norm carried by particles within 2h of a free-surface particle, its centroid, and how much of
it is displacement rather than velocity.

:func:`mode_near` finds, without the full decomposition, the eigenvalue nearest a given
frequency (a sloshing mode's): its rate is the step's own damping of that wave
(``tools/porous_sloshing.py``, ``tests/test_porous.py``).

Cost: 4 ``n_fluid`` steps and a dense eigen-decomposition of a ``4 n_fluid`` square matrix
(400 fluid particles: 1600 x 1600, about 10 s on one core). For small cases only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .engine.neighbours import build_neighbour_list
from .engine.operators import near_flagged

__all__ = ["Mode", "StabilityReport", "step_jacobian", "stability_modes", "linear_stability", "mode_near",
           "tight_simulation"]


@dataclass(frozen=True)
class Mode:
    rate: float  #: growth rate ln|λ|/Δt (1/s); positive grows
    frequency: float  #: |arg λ| / (2 π Δt) (Hz); 0 for a real eigenvalue
    surface_share: float  #: share of the mode's norm on particles within 2h of a free-surface particle
    centroid: tuple  #: norm-weighted mean position of the mode (m)
    displacement_share: float  #: share of the norm in positions (x in D0) rather than velocities (u in D0/Δt)


@dataclass(frozen=True)
class StabilityReport:
    dt: float
    n_fluid: int
    rates: np.ndarray  #: every growth rate, largest first (1/s)
    frequencies: np.ndarray  #: matching frequencies (Hz)
    modes: list  #: the leading modes, largest rate first

    @property
    def max_rate(self) -> float:
        return float(self.rates[0])

    @property
    def n_growing(self) -> int:
        """Modes growing faster than 0.01 /s (an e-folding time under 100 s)."""
        return int((self.rates > 0.01).sum())


class _StepMap:
    """The step of a simulation as a function of the fluid state, always taken from the same state."""

    def __init__(self, simulation, dt):
        self.st = simulation.stepper
        self.P = self.st.P
        self.dt = dt
        self.nf = self.P.n_fluid
        d0 = simulation.case.particles.spacing
        #: the state's units: positions in D0, velocities in D0/dt
        self.scale = np.concatenate([np.full(2 * self.nf, d0), np.full(2 * self.nf, d0 / dt)])
        self.base = self._snapshot()
        self.st.advance(dt)  # builds the neighbour list (and the PPE hierarchy) at the base state
        self.free_surface = self.P.free_surface.copy()  # the step's flags at the base state
        self._restore()

    def _snapshot(self):
        P, st = self.P, self.st
        return {"x": P.x.copy(), "u": P.u.copy(), "p": P.p.copy(), "rho": P.rho.copy(),
                "fs": P.free_surface.copy(), "kind": P.kind.copy(), "crossed": st.crossed.copy(),
                "contacts": st.wall_contacts, "rest_speed": st.rest_speed}

    def _restore(self):
        P, st, b = self.P, self.st, self.base
        P.x[:] = b["x"]
        P.u[:] = b["u"]
        P.p[:] = b["p"]
        P.rho[:] = b["rho"]
        P.free_surface[:] = b["fs"]
        P.kind[:] = b["kind"]
        st.crossed[:] = b["crossed"]
        st.wall_contacts = b["contacts"]
        st.rest_speed = b["rest_speed"]

    @property
    def state(self):
        nf = self.nf
        return np.concatenate([self.base["x"][:nf].ravel(), self.base["u"][:nf].ravel()])

    def __call__(self, z):
        nf, P = self.nf, self.P
        self._restore()
        P.x[:nf] = z[:2 * nf].reshape(nf, 2)
        P.u[:nf] = z[2 * nf:].reshape(nf, 2)
        self.st.advance(self.dt)
        out = np.concatenate([P.x[:nf].ravel(), P.u[:nf].ravel()])
        self._restore()
        return out


def step_jacobian(simulation, *, dt=None, eps=1e-6):
    """The Jacobian of one step of ``simulation`` about its current state, dimensionless.

    Positions are scaled by D0 and velocities by D0/Δt; column ``j`` is the central difference
    of the step for a perturbation of ``eps`` in those units. Returns ``(J, dt, free_surface)``,
    the last the step's free-surface flags of the centres at the base state. The
    simulation's state is the same afterwards (its neighbour list and reused PPE hierarchy
    may have been rebuilt).
    """
    dt = float(simulation.dt_max if dt is None else dt)
    step = _StepMap(simulation, dt)
    scale = step.scale
    z0 = step.state
    n = z0.size
    J = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = eps * scale[j]
        J[:, j] = (step(z0 + e) - step(z0 - e)) / (2.0 * eps) / scale
    return J, dt, step.free_surface


def stability_modes(J, dt, *, x, near_surface, top=5):
    """Growth rates and frequencies of every eigenvalue of ``J``, and the ``top`` leading modes.

    ``x`` are the fluid positions, ``near_surface`` flags the fluid particles within 2h of a
    free-surface particle (for each mode's ``surface_share``)."""
    lam, vec = np.linalg.eig(J)
    with np.errstate(divide="ignore"):
        rates = np.log(np.abs(lam)) / dt
    freqs = np.abs(np.angle(lam)) / (2.0 * math.pi * dt)
    order = np.argsort(-rates)
    nf = x.shape[0]
    modes, seen = [], 0
    for k in order:
        if seen == top:
            break
        if lam[k].imag < 0.0:  # one of each complex pair
            continue
        v = vec[:, k]
        dx = np.abs(v[:2 * nf].reshape(nf, 2)) ** 2
        du = np.abs(v[2 * nf:].reshape(nf, 2)) ** 2
        w = dx.sum(1) + du.sum(1)
        total = w.sum()
        modes.append(Mode(rate=float(rates[k]), frequency=float(freqs[k]),
                          surface_share=float(w[near_surface].sum() / total),
                          centroid=tuple(float(c) for c in (w[:, None] * x).sum(0) / total),
                          displacement_share=float(dx.sum() / total)))
        seen += 1
    return rates[order], freqs[order], modes


def mode_near(J, dt, frequency, *, tol=0.08, slowest=-1.0):
    """``(frequency, rate)`` of the eigenvalue of ``J`` nearest ``frequency`` (Hz): shift-invert
    Arnoldi about ``exp(2 pi i f dt)``, of the six eigenvalues found the one nearest in frequency
    among those within ``tol`` of it and decaying slower than ``slowest`` (1/s); NaNs if none."""
    from scipy.linalg import lu_factor, lu_solve
    from scipy.sparse.linalg import LinearOperator, eigs

    target = np.exp(complex(0.0, 2.0 * math.pi * frequency * dt))
    lu = lu_factor(J - target * np.eye(J.shape[0]))
    op = LinearOperator(J.shape, matvec=lambda v: lu_solve(lu, v), dtype=complex)
    lam = target + 1.0 / eigs(op, k=6, which="LM", return_eigenvectors=False)
    freq = np.abs(np.angle(lam)) / (2.0 * math.pi * dt)
    rate = np.log(np.abs(lam)) / dt
    ok = (np.abs(freq - frequency) < tol * frequency) & (rate > slowest)
    if not ok.any():
        return float("nan"), float("nan")
    j = np.flatnonzero(ok)[np.argmin(np.abs(freq[ok] - frequency))]
    return float(freq[j]), float(rate[j])


def tight_simulation(case):
    """A :class:`~ispher.simulation.Simulation` of ``case`` with the PPE solved to 1e-13 (finite
    differences of an iterative solve at a loose tolerance measure the solver), no output."""
    from .simulation import Simulation

    ppe = case.ppe.model_copy(update={"tol": 1e-13, "max_iter": max(case.ppe.max_iter, 3000)})
    return Simulation(case.model_copy(update={"ppe": ppe}), out_dir=None, progress=False)


def linear_stability(case, *, settle=0.0, eps=1e-6, top=5, dt=None) -> StabilityReport:
    """Build ``case``, take ``settle`` seconds of steps of Δt (default: the case's largest, the step a
    run at rest settles to), and return the stability of the step about that state.

    The PPE is solved to a relative residual of 1e-13 whatever ``ppe.tol`` says
    (:func:`tight_simulation`)."""
    sim = tight_simulation(case)
    dt = float(sim.dt_max if dt is None else dt)
    for _ in range(round(settle / dt)):
        sim.stepper.advance(dt)
    J, dt, surface = step_jacobian(sim, dt=dt, eps=eps)
    st, P = sim.stepper, sim.particles
    nf, nc = P.n_fluid, P.n_centre
    offsets, indices = build_neighbour_list(P.x, nc, 2.0 * st.h)
    flags = np.zeros(nc, np.bool_)
    flags[:nf] = surface[:nf]
    near = near_flagged(P.x, flags, nf, nc, offsets, indices, 2.0 * st.h)[:nf]
    rates, freqs, modes = stability_modes(J, dt, x=P.x[:nf].copy(), near_surface=near, top=top)
    return StabilityReport(dt=dt, n_fluid=nf, rates=rates, frequencies=freqs, modes=modes)
