"""The tank-at-rest monitor of the stability checks: is water held still for a long time still still?

:class:`RestMonitor` is an ``on_step`` callback of :meth:`ispher.simulation.Simulation.run`
for a case of water at rest in a rectangular tank (one fluid block from the floor,
``geometry.tank``). Every ``every`` seconds of simulated time it records a
:class:`RestSample`:

- the pressure against hydrostatics, ``mean(p) / mean(rho0 g (H - y))`` over the fluid
  particles of two bands: the bottom (``y < 1.75 D0``) and mid-depth
  (``|y - H/2| < 1.5 D0``) (averaged over a band: single particles carry the noise of the
  projection, the band the error of the scheme);
- the drift: the largest distance of a fluid particle (by ``id``, the fluid block is
  re-sorted) from where it started, in units of D0, and the largest speed;
- leaks: fluid particles outside the tank's interior ``[0, L] x [0, inf)`` and the run's
  count of wall crossings.

It does no I/O; :meth:`RestMonitor.worst` summarises the samples after a time.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["RestSample", "RestMonitor"]


@dataclass(frozen=True)
class RestSample:
    t: float
    p_ratio_bottom: float
    p_ratio_mid: float
    drift_max_d0: float
    speed_max: float
    n_outside: int
    wall_crossings: int


class RestMonitor:
    """Samples a tank at rest every ``every`` s of simulated time (and at the first step)."""

    def __init__(self, sim, *, every: float):
        case = sim.case
        if case.geometry.tank is None or len(case.geometry.fluid_blocks) != 1:
            raise ValueError("RestMonitor needs a case with geometry.tank and one fluid block")
        block = case.geometry.fluid_blocks[0]
        self.depth = float(block.origin[1] + block.size[1])
        self.length = float(case.geometry.tank.length)
        self.d0 = float(case.particles.spacing)
        self.rho_g = float(case.fluid.density) * float(np.linalg.norm(case.fluid.gravity))
        P = sim.particles
        nf = P.n_fluid
        self._start = np.empty((int(P.id[:nf].max()) + 1, 2))
        self._start[P.id[:nf]] = P.x[:nf]
        self.every = float(every)
        self._next = 0.0
        self.samples: list[RestSample] = []

    def _ratio(self, y: np.ndarray, p: np.ndarray, band: np.ndarray) -> float:
        if not band.any():
            return math.nan
        return float(p[band].mean() / (self.rho_g * (self.depth - y[band])).mean())

    def sample(self, sim) -> RestSample:
        P = sim.particles
        nf = P.n_fluid
        x, u, p = P.x[:nf], P.u[:nf], P.p[:nf]
        y = x[:, 1]
        drift = np.linalg.norm(x - self._start[P.id[:nf]], axis=1).max() / self.d0
        outside = int(((x[:, 0] < 0) | (x[:, 0] > self.length) | (y < 0)).sum())
        s = RestSample(float(sim.t), self._ratio(y, p, y < 1.75 * self.d0),
                       self._ratio(y, p, np.abs(y - self.depth / 2) < 1.5 * self.d0), float(drift),
                       float(np.linalg.norm(u, axis=1).max()), outside, int(sim.stepper.wall_crossings))
        self.samples.append(s)
        return s

    def __call__(self, sim, _report) -> None:
        if sim.t >= self._next - 1e-12:
            self.sample(sim)
            while self._next <= sim.t + 1e-12:
                self._next += self.every

    def worst(self, *, after: float = 0.0) -> dict:
        """The largest |ratio - 1| of each band, drift, speed and leak counts over samples at t >= after."""
        use = [s for s in self.samples if s.t >= after - 1e-12]
        if not use:
            raise ValueError(f"no samples at t >= {after:g} s")
        return {"p_error_bottom": max(abs(s.p_ratio_bottom - 1) for s in use),
                "p_error_mid": max(abs(s.p_ratio_mid - 1) for s in use),
                "drift_max_d0": max(s.drift_max_d0 for s in use),
                "speed_max": max(s.speed_max for s in use),
                "n_outside": max(s.n_outside for s in use),
                "wall_crossings": use[-1].wall_crossings}
