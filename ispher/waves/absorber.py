"""Active absorbing wall: a piston moved by the surface elevation measured in front of it.

A long wave reaching a wall that moves with the wave's own depth-averaged velocity passes
"through" it: the wall makes room for the water the wave brings instead of sending it back.
This is the active wave absorption of wave flumes (Schaeffer & Klopman 2000, "Review of
multidirectional active wave absorption methods", J. Waterway Port Coastal Ocean Eng. 126,
88-97; in SPH, the AWAS of Altomare et al. 2017, Coastal Eng. 127, 37-54). In linear shallow
water a wave travelling towards the wall has ``u = eta sqrt(g/d)``; superposing the
incident and the reflected waves, a wall driven by the total elevation at its face at that
velocity reflects nothing. Not in the thesis, whose only absorber is the damping zone of eq.
3.27-3.28 (:mod:`ispher.waves.absorbing`): a velocity-only zone in a closed flume cannot
remove a solitary wave's volume, which comes back as a long wave (docs/validation.md).

Two laws for the wall's velocity ``U`` (in the direction away from the fluid):

* ``linear``: ``U = eta sqrt(g/d)`` (Schaeffer & Klopman 2000, shallow-water limit);
* ``mass_flux``: ``U = c eta / (d + eta)`` with the local celerity ``c = sqrt(g (d + eta))``,
  i.e. ``U = eta sqrt(g / (d + eta))``: the depth-averaged velocity of a permanent-form
  wave (mass conservation, ``U (d + eta) = c eta``), which is Goring's paddle law (thesis
  eq. 3.25) read backwards; at a solitary wave's crest (c = sqrt(g(d + A))) it is exact.

The elevation is read by the column gauge (:class:`ispher.probes.GaugeProbe`) at
``gauge_distance`` in front of the face, moving with it, relative to its reading at the
start (so the gauge's own offset does not drive the wall: a constant error of 1 mm would
move it 8 mm/s on d = 0.15 m). The reading leads the face by ``gauge_distance / c`` for an
incoming wave; a first-order low-pass filter of time constant ``filter_time`` (by default
that lead) takes the particle noise out and cancels the lead to first order. The wall's
position is integrated with the trapezoidal rule, and its acceleration is the change of
its velocity over the step (for the Neumann condition of its dummies). It stops at its stroke, which
:mod:`ispher.waves` caps at the room behind it (:func:`ispher.waves.room_behind`). The bed under the
wall's stroke must be flat (the start's reading is the datum wherever the gauge goes).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["absorber_velocity", "ActiveAbsorber"]


def absorber_velocity(eta: float, *, depth: float, g: float, law: str) -> float:
    """The wall velocity (m/s, away from the fluid) for elevation ``eta`` in front of it.

    ``linear``: ``eta sqrt(g/d)`` (Schaeffer & Klopman 2000); ``mass_flux``: ``eta sqrt(g /
    (d + eta))``, the depth-averaged velocity ``c eta/(d + eta)`` of a permanent wave of local
    celerity ``c = sqrt(g (d + eta))`` (Goring 1978, thesis eq. 3.25, read backwards)."""
    if law == "linear":
        return eta * math.sqrt(g / depth)
    if law == "mass_flux":
        return eta * math.sqrt(g / max(depth + eta, 1e-3 * depth))
    raise ValueError(f"unknown absorber law {law!r}: 'linear' or 'mass_flux'")


class ActiveAbsorber:
    """The absorbing wall's controller: elevation in, ``(X, V, a)`` of the wall out.

    ``read(X)`` returns the column gauge's water depth at ``gauge_distance`` in front of the
    face displaced by ``X``; ``direction`` is +1 when the fluid lies on the wall's -x side
    (the wall retreats to +x under a crest), -1 otherwise."""

    def __init__(self, *, depth: float, g: float, law: str, direction: float, filter_time: float,
                 stroke: float | None, read):
        self.depth, self.g, self.law = float(depth), float(g), law
        self.direction = float(direction)
        self.filter_time = float(filter_time)
        self.stroke = stroke
        self.read = read
        self.datum = None  # the gauge's reading at the start
        self.eta = 0.0  # filtered elevation
        self.X, self.V, self.a = 0.0, 0.0, 0.0
        self.stopped_at = None  # the time the wall first reached its stroke limit
        self.X_max = 0.0  # the largest |X| so far

    def advance(self, t: float, dt: float) -> tuple[float, float, float]:
        """Read the elevation of the state at ``t`` and move the wall to ``t + dt``: ``(X, V, a)``."""
        depth_read = self.read(self.X)
        if self.datum is None:
            self.datum = depth_read
        raw = depth_read - self.datum
        if self.filter_time > 0.0:
            self.eta += (1.0 - math.exp(-dt / self.filter_time)) * (raw - self.eta)
        else:
            self.eta = raw
        V = self.direction * absorber_velocity(self.eta, depth=self.depth, g=self.g, law=self.law)
        X = self.X + 0.5 * dt * (self.V + V)
        if self.stroke is not None and abs(X) > self.stroke:
            X, V = math.copysign(self.stroke, X), 0.0
            if self.stopped_at is None:
                self.stopped_at = t + dt
        self.a = (V - self.V) / dt
        self.X, self.V = X, V
        self.X_max = max(self.X_max, abs(X))
        return self.X, self.V, self.a

    # what a checkpoint keeps, so that a resumed run moves the wall as the uninterrupted one
    STATE_KEYS = ("datum", "eta", "X", "V", "a", "X_max", "stopped_at")
    _OPTIONAL = ("datum", "stopped_at")  # None is kept as NaN

    def state(self) -> dict:
        return {f"absorber_{k}": np.float64(np.nan if getattr(self, k) is None else getattr(self, k))
                for k in self.STATE_KEYS}

    def restore(self, state: dict) -> None:
        for k in self.STATE_KEYS:
            key = f"absorber_{k}"
            if key in state:
                v = float(state[key])
                setattr(self, k, None if (k in self._OPTIONAL and math.isnan(v)) else v)
