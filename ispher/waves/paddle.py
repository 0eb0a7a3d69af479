"""Piston wave maker: a named wall moved rigidly in x (thesis 3.6.3, eq. 3.25).

Two laws give the displacement ``X(t)`` (from the paddle's initial position), its
velocity ``V = dX/dt`` and acceleration ``a = dV/dt``:

* :class:`GoringMotion`: Goring (1978), thesis eq. 3.25, as restated in
  ``reference/FORMULAS.md``: ``dX/dt = c eta(X, t) / (d + eta(X, t))`` with
  ``eta = A sech^2(theta)``, ``theta = k (c t - X - lambda)``, ``k = sqrt(3A/(4d^3))``,
  ``c = sqrt(g (d + A))``; ``k lambda = arccosh(1/sqrt(eps))`` puts ``eta = eps A`` at the
  paddle at t = 0. Integrated explicitly in time (RK4 on a table much finer than the
  flow step), no implicit solve; the stroke tends to ``S = 2A/(kd) = sqrt(16 A d / 3)``.
* :class:`SeriesMotion`: a user time series of displacement; X is its not-a-knot cubic
  spline, so that V and a are the spline's first and second derivatives (consistent with
  X and finite). Before the first and after the last sample the paddle holds still.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .solitary import celerity, wave_number


class GoringMotion:
    """Goring's (1978) solitary-wave piston law (thesis eq. 3.25), integrated to ``t_end``.

    The integration step is a fixed 1e-3 of the wave's time scale 1/(k c), whatever ``t_end``: a run
    to 7 s moves the paddle as the first 7 s of a run to 20 s, bit for bit (with a step that
    divided ``t_end`` the two differed by round-off, and a solitary wave's crest 12 m on by 5 %)."""

    def __init__(self, *, amplitude: float, depth: float, g: float, start_ratio: float, t_end: float):
        self.A, self.d = amplitude, depth
        self.k = wave_number(amplitude, depth)
        self.c = celerity(amplitude, depth, g)
        self.lam = math.acosh(1.0 / math.sqrt(start_ratio)) / self.k
        dt = 1e-3 / (self.k * self.c)  # 1e-3 of the wave's time scale
        n = max(int(math.ceil(t_end / dt)), 16)
        self.t = dt * np.arange(n + 1)  # to t_end or beyond
        X = np.zeros(n + 1)
        for i in range(n):  # classical RK4 of dX/dt = V(t, X)
            t, x = self.t[i], X[i]
            k1 = self.velocity_at(t, x)
            k2 = self.velocity_at(t + dt / 2, x + dt / 2 * k1)
            k3 = self.velocity_at(t + dt / 2, x + dt / 2 * k2)
            k4 = self.velocity_at(t + dt, x + dt * k3)
            X[i + 1] = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.X = X

    @property
    def stroke(self) -> float:
        """``S = 2A/(kd) = sqrt(16 A d / 3)`` (Goring 1978)."""
        return 2.0 * self.A / (self.k * self.d)

    def velocity_at(self, t, X):
        """``dX/dt = c eta / (d + eta) = c A / (d cosh^2(theta) + A)`` (Goring 1978)."""
        theta = self.k * (self.c * t - X - self.lam)
        return self.c * self.A / (self.d * np.cosh(theta) ** 2 + self.A)

    def __call__(self, t: float) -> tuple[float, float, float]:
        """``(X, V, a)`` at time t (m, m/s, m/s^2)."""
        X = float(np.interp(t, self.t, self.X))
        V = float(self.velocity_at(t, X))
        theta = self.k * (self.c * t - X - self.lam)
        ch = math.cosh(theta)
        # a = dV/dt = -c A d 2 cosh sinh dtheta/dt / (d cosh^2 + A)^2, dtheta/dt = k (c - V)
        a = -self.c * self.A * self.d * 2.0 * ch * math.sinh(theta) * self.k * (self.c - V) \
            / (self.d * ch * ch + self.A) ** 2
        return X, V, a


def read_series(path: str) -> tuple[np.ndarray, np.ndarray]:
    """Two columns ``t, displacement`` from a CSV file (an optional header line)."""
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as err:
        raise ValueError(f"waves.paddle.series.file = {path!r}: cannot read it ({err.strerror or err})") from None
    rows = []
    for n, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        parts = line.replace(";", ",").split(",")
        try:
            rows.append([float(parts[0]), float(parts[1])])
        except (ValueError, IndexError):
            if rows or n > 1:
                raise ValueError(f"waves.paddle.series.file = {path!r}: line {n} is not two numbers "
                                 f"'t, displacement': {line.strip()[:60]!r}") from None
    data = np.asarray(rows, float).reshape(-1, 2)
    if len(data) < 4:
        raise ValueError(f"waves.paddle.series.file = {path!r}: {len(data)} samples; need at least 4 "
                         "(t, displacement) rows")
    if np.any(np.diff(data[:, 0]) <= 0.0):
        raise ValueError(f"waves.paddle.series.file = {path!r}: the times must increase strictly")
    return data[:, 0], data[:, 1]


class SeriesMotion:
    """Piston displacement from a CSV time series; V, a from its cubic spline."""

    def __init__(self, path: str):
        from scipy.interpolate import CubicSpline

        t, X = read_series(path)
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self.X0 = float(X[0])  # displacement is relative to the paddle's position in the case
        self.spline = CubicSpline(t, X - X[0], bc_type="not-a-knot")

    def __call__(self, t: float) -> tuple[float, float, float]:
        if t <= self.t0:
            return 0.0, 0.0, 0.0
        if t >= self.t1:
            return float(self.spline(self.t1)), 0.0, 0.0
        s = self.spline
        return float(s(t)), float(s(t, 1)), float(s(t, 2))
