"""Wave generation and absorption (issue 4): initial solitary wave, piston paddle, absorbing zone.

Only what the case names is built: :func:`runtime_waves` returns None for a case with
no paddle and no absorbing zone (the initial solitary wave is a build-time matter,
:mod:`ispher.geometry.build`), and the step then pays nothing.

Hooks the step calls (:class:`ispher.step.ISPHStep`), all in place on the particle arrays:

* ``before_step(t, dt)`` (called by the run, which owns t): the paddle's wall and dummy
  particles go to ``X(t + dt)`` with velocity ``V(t + dt)``, where the fluid is predicted
  to be when the PPE is solved. Their velocity enters ``div u*`` and so the PPE as the
  wall's normal velocity (a moving Neumann wall).
* ``moving``: indices of the moving boundary particles (the neighbour list must be
  rebuilt when they have moved by half its skin).
* ``dummy_pressure(p, x)``: the Neumann condition of an accelerating wall is
  ``dP/dn = rho0 (g - a) . n`` (momentum at the wall, ``Du/dt = a``), so a paddle dummy
  gets ``P_d = P_w + rho0 (g - a) . (x_d - x_w)``; the step has added the gravity part,
  this adds ``-rho0 a . (x_d - x_w)``.
* ``after_correction(x, u)``: the absorbing zones damp the corrected fluid velocity.
"""
from __future__ import annotations

import numpy as np

__all__ = ["runtime_waves", "WaveRuntime"]


class WaveRuntime:
    """The run-time part of ``case.waves`` for one built scene."""

    def __init__(self, case, particles, scene):
        from ..particles import MOVING

        waves = case.waves
        P = particles
        self.rho0 = case.fluid.density
        self.motion = None
        self.moving = np.zeros(0, np.int64)
        self.absorbing = None
        self.X = 0.0
        self.V = 0.0
        self.a = 0.0
        if waves.paddle is not None:
            from .paddle import GoringMotion, SeriesMotion

            pad = waves.paddle
            if pad.goring is not None:
                gor = pad.goring
                self.motion = GoringMotion(amplitude=gor.amplitude, depth=gor.depth,
                                           g=float(np.linalg.norm(case.fluid.gravity)),
                                           start_ratio=gor.start_ratio, t_end=case.time.end)
            else:
                self.motion = SeriesMotion(pad.series.file)
            nf = P.n_fluid
            self.moving = nf + np.flatnonzero(P.kind[nf:] == MOVING)
            self.x0 = P.x[self.moving, 0].copy()
            nc = P.n_centre
            dummies = np.flatnonzero(P.kind[nc:] == MOVING)
            self.dummy = nc + dummies
            self.dummy_wall = P.wall_of[nc - nf + dummies]
        if waves.absorbing:
            from .absorbing import AbsorbingZones

            xs = np.concatenate([pts[:, 0] for _, pts in scene.polylines])
            self.absorbing = AbsorbingZones(waves.absorbing, float(xs.min()), float(xs.max()))
        self.P = P

    def before_step(self, t: float, dt: float) -> None:
        if self.motion is None:
            return
        self.X, self.V, self.a = self.motion(t + dt)
        self.P.x[self.moving, 0] = self.x0 + self.X
        self.P.u[self.moving, 0] = self.V
        self.P.u[self.moving, 1] = 0.0

    def dummy_pressure(self, p: np.ndarray, x: np.ndarray) -> None:
        if self.motion is None or self.a == 0.0:
            return
        p[self.dummy] -= self.rho0 * self.a * (x[self.dummy, 0] - x[self.dummy_wall, 0])

    def after_correction(self, x: np.ndarray, u: np.ndarray, dt: float) -> None:
        if self.absorbing is not None:
            nf = self.P.n_fluid
            self.absorbing.damp(x[:nf], u[:nf], dt)


def runtime_waves(case, particles, scene) -> WaveRuntime | None:
    """The wave hooks of a case, or None if it has no paddle and no absorbing zone."""
    waves = case.waves
    if waves is None or (waves.paddle is None and not waves.absorbing):
        return None
    return WaveRuntime(case, particles, scene)
