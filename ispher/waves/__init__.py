"""Wave generation and absorption (issue 4): initial solitary wave, piston paddle, absorbing zone,
active absorbing wall.

Only what the case names is built: :func:`runtime_waves` returns None for a case with
no paddle, no absorbing zone and no absorbing wall (the initial solitary wave is a build-time
matter, :mod:`ispher.geometry.build`), and the step then pays nothing.

The paddle and the absorbing wall are pistons: named walls whose wall and dummy particles
(kind MOVING) move rigidly in x. Hooks the step calls (:class:`ispher.step.ISPHStep`), all in
place on the particle arrays:

* ``before_step(t, dt)`` (called by the run, which owns t): the paddle's particles go to
  ``X(t + dt)`` with velocity ``V(t + dt)``, where the fluid is predicted to be when the
  PPE is solved; the absorbing wall reads the elevation in front of it from the state at t
  and goes to its ``X(t + dt)``, ``V(t + dt)`` (:mod:`ispher.waves.absorber`). A piston's
  velocity enters ``div u*`` and so the PPE as the wall's normal velocity (a moving Neumann wall).
* ``moving``: indices of the moving boundary particles (the neighbour list must be
  rebuilt when they have moved by half its skin).
* ``dummy_pressure(p, x)``: the Neumann condition of an accelerating wall is
  ``dP/dn = rho0 (g - a) . n`` (momentum at the wall, ``Du/dt = a``), so a piston's dummy
  gets ``P_d = P_w + rho0 (g - a) . (x_d - x_w)``; the step has added the gravity part,
  this adds ``-rho0 a . (x_d - x_w)``.
* ``after_correction(x, u)``: the absorbing zones damp the corrected fluid velocity.
* ``resume_state()`` / ``restore_resume_state(state)``: the absorbing wall's controller in a checkpoint.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["runtime_waves", "WaveRuntime", "room_behind"]


class _Piston:
    """A wall moved rigidly in x: its wall and dummy particles, and each dummy's wall particle."""

    def __init__(self, P, wall_index: int, scene):
        walls = scene.walls
        nf, nw = P.n_fluid, P.n_wall
        self.dummy = nf + nw + np.flatnonzero(walls.dummy_wall_name == wall_index)
        self.index = np.concatenate([nf + np.flatnonzero(walls.wall_name == wall_index), self.dummy])
        self.x0 = P.x[self.index, 0].copy()
        self.dummy_wall = P.wall_of[self.dummy - nf]
        self.X = self.V = self.a = 0.0

    def move(self, P, X: float, V: float, a: float) -> None:
        self.X, self.V, self.a = X, V, a
        P.x[self.index, 0] = self.x0 + X
        P.u[self.index, 0] = V
        P.u[self.index, 1] = 0.0


class WaveRuntime:
    """The run-time part of ``case.waves`` for one built scene."""

    def __init__(self, case, particles, scene):
        waves = case.waves
        P = particles
        self.rho0 = case.fluid.density
        g = float(np.linalg.norm(case.fluid.gravity))
        self.motion = None
        self.paddle = None
        self.absorber = None
        self.absorber_wall = None
        self.absorbing = None
        names = [n for n, _ in scene.polylines]
        if waves.paddle is not None:
            from .paddle import GoringMotion, SeriesMotion

            pad = waves.paddle
            if pad.goring is not None:
                gor = pad.goring
                self.motion = GoringMotion(amplitude=gor.amplitude, depth=gor.depth, g=g,
                                           start_ratio=gor.start_ratio, t_end=case.time.end)
            else:
                self.motion = SeriesMotion(pad.series.file)
            self.paddle = _Piston(P, names.index(pad.wall), scene)
        if waves.absorber is not None:
            self.absorber_wall, self.absorber = _absorber(waves.absorber, P, scene, names, g)
        pistons = [p for p in (self.paddle, self.absorber_wall) if p is not None]
        self.pistons = pistons
        self.moving = np.concatenate([p.index for p in pistons]) if pistons else np.zeros(0, np.int64)
        if waves.absorbing:
            from .absorbing import AbsorbingZones

            xs = np.concatenate([pts[:, 0] for _, pts in scene.polylines])
            self.absorbing = AbsorbingZones(waves.absorbing, float(xs.min()), float(xs.max()))
        self.P = P

    @property
    def X(self) -> float:
        """The paddle's displacement (m)."""
        return self.paddle.X if self.paddle is not None else 0.0

    def before_step(self, t: float, dt: float) -> None:
        if self.paddle is not None:
            self.paddle.move(self.P, *self.motion(t + dt))
        if self.absorber is not None:
            self.absorber_wall.move(self.P, *self.absorber.advance(t, dt))

    def dummy_pressure(self, p: np.ndarray, x: np.ndarray) -> None:
        for piston in self.pistons:
            if piston.a != 0.0:
                d = piston.dummy
                p[d] -= self.rho0 * piston.a * (x[d, 0] - x[piston.dummy_wall, 0])

    def after_correction(self, x: np.ndarray, u: np.ndarray, dt: float) -> None:
        if self.absorbing is not None:
            nf = self.P.n_fluid
            self.absorbing.damp(x[:nf], u[:nf], dt)

    def resume_state(self) -> dict:
        """The absorbing wall's controller state (the paddle's law is a function of t; the wall's own
        X, V, a are the controller's last output)."""
        return {} if self.absorber is None else self.absorber.state()

    def restore_resume_state(self, state) -> None:
        if self.absorber is not None:
            self.absorber.restore(state)
            w, ab = self.absorber_wall, self.absorber
            w.X, w.V, w.a = ab.X, ab.V, ab.a


def _absorber(spec, P, scene, names, g):
    """The absorbing wall's piston and its controller (:mod:`ispher.waves.absorber`)."""
    from ..probes import GaugeProbe, column_kernel
    from .absorber import ActiveAbsorber

    w = names.index(spec.wall)
    piston = _Piston(P, w, scene)
    pts = np.asarray(scene.polylines[w][1], float)
    face = float(pts[0, 0])
    # fluid on the left of travel: a segment going up has the fluid on its -x side
    direction = 1.0 if pts[1, 1] > pts[0, 1] else -1.0
    distance = spec.gauge_distance if spec.gauge_distance is not None else 2.0 * scene.h
    lead = distance / np.sqrt(g * spec.depth)
    filter_time = spec.filter_time if spec.filter_time is not None else lead
    s, w1 = column_kernel(scene.h)
    # the wall stops before its dummies reach the nearest other wall on its dry side
    thickness = float(np.max(direction * (P.x[piston.index, 0] - face)))
    room = room_behind(scene.polylines, w, face, direction, float(pts[:, 1].min()), float(pts[:, 1].max()))
    limit = room - thickness - 0.5 * scene.wall_spacing
    stroke = limit if spec.stroke is None else min(spec.stroke, limit)

    def read(X: float) -> float:
        gauge = GaugeProbe("absorber", face + X - direction * distance, 0.0, 0.0, s, w1, 2.0 * scene.h,
                           scene.rho0)
        return gauge.sample(P)

    return piston, ActiveAbsorber(depth=spec.depth, g=g, law=spec.law, direction=direction,
                                  filter_time=filter_time, stroke=None if math.isinf(stroke) else max(stroke, 0.0),
                                  read=read)


def room_behind(polylines, index, face, direction, y0, y1) -> float:
    """Distance (m) from a vertical wall at x = ``face`` (polyline ``index``, from y0 to y1) to the nearest
    point of another wall on its dry side (``direction`` +1: x > face) between those heights (a wall
    touching y0 or y1 only, the floor it stands on, does not count); inf if there is none."""
    best = math.inf
    for i, (_, pts) in enumerate(polylines):
        if i == index:
            continue
        pts = np.asarray(pts, float)
        for a, b in zip(pts[:-1], pts[1:]):
            lo, hi = min(a[1], b[1]), max(a[1], b[1])
            if a[1] == b[1]:
                if not y0 < a[1] < y1:
                    continue
                xs = (a[0], b[0])
            else:
                if hi <= y0 or lo >= y1:
                    continue
                ya, yb = max(lo, y0), min(hi, y1)
                xs = tuple(a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) for y in (ya, yb))
            ds = [direction * (x - face) for x in xs]
            if max(ds) <= 0.0:
                continue
            best = min(best, max(min(ds), 0.0))
    return best


def runtime_waves(case, particles, scene) -> WaveRuntime | None:
    """The wave hooks of a case, or None if it has no paddle, no absorbing zone and no absorbing wall."""
    waves = case.waves
    if waves is None or (waves.paddle is None and not waves.absorbing and waves.absorber is None):
        return None
    return WaveRuntime(case, particles, scene)
