"""Guards: the checks a step's new state must pass before it replaces the last good one.

Each guard has a name (``SimulationFailed.guard``, ``summary.json: guard``) and a
message that says what was seen and what to try:

- ``non_finite``: a fluid position or velocity, or a pressure, is NaN or Inf (step);
- ``speed_limit``: a fluid speed exceeds ``guards.max_speed`` (step);
- ``left_domain``: a fluid particle is outside the scene's domain box (step); with
  ``guards.escaped: remove`` one that left above the box's floor is removed instead;
- ``wall_crossing``: a fluid particle is behind a wall, with ``guards.wall_crossing: stop``;
  ``warn`` counts it (``summary.json: wall_crossings``) and goes on (step);
- ``ppe_not_converged``: the PCG solve missed ``ppe.tol``, with ``ppe.on_failure: stop`` (step);
- ``dt_collapse``: the adaptive time step fell below ``1e-6 time.dt_max`` (run).

The step raises before it commits, so the particles still hold the last good state,
which the run writes (particles.*, probes.csv up to it, summary.json ``status: failed``).

The speed bound: a fluid released from rest falls at most ``sqrt(2 g H)`` over the height
``H`` of the scene; jets at impact reach a few times that. ``10 sqrt(2 g H)`` is beyond
any physical flow of the scene, so a speed above it means the run is blowing up; it
shows in the velocity a few steps before NaNs do.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .engine.jit import jit

__all__ = ["SimulationFailed", "StateGuard", "GUARDS", "auto_max_speed", "scene_height"]

GUARDS = ("non_finite", "speed_limit", "left_domain", "wall_crossing", "ppe_not_converged", "dt_collapse")

#: ``guards.max_speed: auto`` is this many times the free-fall speed ``sqrt(2 g H)``
AUTO_SPEED_FACTOR = 10.0


class SimulationFailed(RuntimeError):
    """A guard fired: the state can no longer be trusted. ``guard`` names which one."""

    def __init__(self, guard: str, message: str):
        super().__init__(message)
        self.guard = guard


def scene_height(scene) -> float:
    """Vertical extent (m) of the walls and the fluid blocks' tallest column, whichever is larger."""
    ys = np.concatenate([np.asarray(pts, float)[:, 1] for _, pts in scene.polylines]) if scene.polylines \
        else np.zeros(1)
    return max(float(ys.max() - ys.min()), float(scene.fluid_height))


def auto_max_speed(case, scene) -> float:
    """``10 sqrt(2 g H)``, H from :func:`scene_height` (g = 9.81 m/s2 for a case without gravity)."""
    g = case.fluid.gravity_scale
    return AUTO_SPEED_FACTOR * math.sqrt(2.0 * g * scene_height(scene))


@jit
def _state_passes(x, u, p, max_speed2, lo, hi):
    """Whether every position, velocity and pressure is finite, every speed within the bound and every
    position inside ``[lo, hi]``: one compiled pass for the common case, where nothing needs reporting
    (the numpy checks that name what failed then run only when this is False)."""
    for i in range(x.shape[0]):
        x0 = x[i, 0]
        x1 = x[i, 1]
        u0 = u[i, 0]
        u1 = u[i, 1]
        if not (np.isfinite(x0) and np.isfinite(x1) and np.isfinite(u0) and np.isfinite(u1)):
            return False
        if u0 * u0 + u1 * u1 > max_speed2:
            return False
        if x0 < lo[0] or x0 > hi[0] or x1 < lo[1] or x1 > hi[1]:
            return False
    for i in range(p.shape[0]):
        if not np.isfinite(p[i]):
            return False
    return True


@dataclass(frozen=True)
class StateGuard:
    """The checks of a new state, configured once from the case (``guards`` section)."""

    lo: np.ndarray
    hi: np.ndarray
    max_speed: float
    max_speed_auto: bool
    stop_on_crossing: bool
    remove_escaped: bool = False

    @classmethod
    def from_case(cls, case, scene) -> "StateGuard":
        auto = case.guards.max_speed == "auto"
        vmax = auto_max_speed(case, scene) if auto else float(case.guards.max_speed)
        return cls(np.asarray(scene.domain_lo, float), np.asarray(scene.domain_hi, float), vmax, auto,
                   case.guards.wall_crossing == "stop", case.guards.escaped == "remove")

    def check(self, *, x, u, p, ids, dt: float, crossing, removed=None) -> None:
        """Raise :class:`SimulationFailed` if the new state fails a guard.

        ``x``, ``u``: (n_fluid, 2) new fluid positions and velocities; ``p``: new pressures
        (all particles); ``ids``: particle ids of the fluid rows; ``crossing``: fluid rows
        newly found behind a wall; ``removed``: rows out of the flow. A row that escapes here
        (in the shift, after :meth:`check_state`) is outside the domain, without neighbours, and is
        parked by the next step's :meth:`check_state`.
        """
        self.check_state(x=x, u=u, p=p, ids=ids, dt=dt, removed=removed)
        if self.stop_on_crossing and len(crossing):
            k = int(crossing[0])
            raise SimulationFailed(
                "wall_crossing",
                f"{len(crossing)} fluid particles crossed a wall (first: id {int(ids[k])} at {_point(x[k])}, "
                f"dt = {dt:.3e} s). Try a smaller time.cfl or more boundaries.dummy_layers; "
                "guards.wall_crossing: warn counts crossings and goes on.")

    def check_state(self, *, x, u, p, ids, dt: float, removed=None) -> np.ndarray:
        """The guards that need no neighbours (finite, speed, domain): to run before a neighbour
        list is built at ``x``, which NaNs or a particle far away would break.

        ``removed``: fluid rows already out of the flow (parked), not checked for the domain.
        Returns the fluid rows that escaped above the domain's floor with ``remove_escaped``
        (the caller parks them); empty otherwise."""
        if _state_passes(x, u, p, self.max_speed ** 2, self.lo, self.hi):
            return np.zeros(0, np.int64)
        for name, arr in (("position", x), ("velocity", u), ("pressure", p)):
            bad = ~np.isfinite(arr)
            if bad.any():
                rows = np.flatnonzero(bad.reshape(len(arr), -1).any(axis=1))
                first = f"particle id {int(ids[rows[0]])}" if name != "pressure" else f"particle {int(rows[0])}"
                raise SimulationFailed(
                    "non_finite",
                    f"{rows.size} particles have a non-finite {name} (first: {first}, dt = {dt:.3e} s). "
                    "Try a smaller time.cfl or ppe.alpha closer to 0.")
        speed2 = np.einsum("ij,ij->i", u, u)
        fast = np.flatnonzero(speed2 > self.max_speed ** 2)
        if fast.size:
            k = fast[np.argmax(speed2[fast])]
            bound = (f"guards.max_speed = auto = {self.max_speed:.3g} m/s (10 sqrt(2 g H), H the height of "
                     "the scene)" if self.max_speed_auto else f"guards.max_speed = {self.max_speed:g} m/s")
            raise SimulationFailed(
                "speed_limit",
                f"{fast.size} fluid particles move faster than {bound}: the fastest, id {int(ids[k])} at "
                f"{_point(x[k])}, at {math.sqrt(speed2[k]):.3g} m/s (dt = {dt:.3e} s); the run is blowing up. "
                "Try a smaller time.cfl, ppe.alpha closer to 0 or a finer particles.spacing; raise "
                "guards.max_speed if such speeds are physical in this case.")
        lo, hi = self.lo, self.hi
        outside = ((x < lo) | (x > hi)).any(axis=1)
        if removed is not None:
            outside &= ~removed
        escaped = np.zeros(0, np.int64)
        if self.remove_escaped:
            up = outside & (x[:, 1] >= lo[1])
            escaped = np.flatnonzero(up)
            outside &= ~up
        out = np.flatnonzero(outside)
        if out.size:
            raise SimulationFailed(
                "left_domain",
                f"{out.size} fluid particles left the domain [{lo[0]:.3g}, {hi[0]:.3g}] x [{lo[1]:.3g}, "
                f"{hi[1]:.3g}] m (first: id {int(ids[out[0]])} at {_point(x[out[0]])}). A particle escapes "
                "through a wall (try a smaller time.cfl or more boundaries.dummy_layers) or over the top of "
                "an open tank (make the walls taller if the flow really goes there, or set guards.escaped: "
                "remove to let a splash leave the flow).")
        return escaped


def _point(x) -> str:
    return f"({float(x[0]):.4g}, {float(x[1]):.4g}) m"
