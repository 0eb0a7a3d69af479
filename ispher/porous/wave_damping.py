"""Linear Darcy theory of wave damping over a porous bed: the references of the porous validations.

A bed of depth ``hp`` and Darcy conductivity ``K_h = K_p g / nu`` lies on an impermeable floor
under clear water of depth ``h``. A wave component ``eta = a cos(kx - omega t)`` (or a standing
one) puts the pressure ``rho g a cos(kx) / cosh(kh)`` on the bed; the bed's pore pressure is
harmonic (``div u = 0``, ``u = -(K_p / mu) grad P``) with no flux through the floor, and the
Darcy flow it drives dissipates ``K_h k tanh(k hp) / cosh^2(kh)`` of the component's energy per
second. Its amplitude therefore decays at

    gamma(k) = K_h k tanh(k hp) / (2 cosh^2(kh))                                   (1)

(the energy argument of Reid & Kajiura 1957, Trans. AGU 38, 662-666, there for a bed of
infinite depth, tanh -> 1; first order in ``K_h k / omega``, Darcy flow that follows the wave,
``omega << nu n / K_p``). In the long-wave limit it is the diffusion ``eta_t + (h u)_x =
K_h hp eta_xx`` of a thin bed, ``gamma = K_h hp k^2 / 2``.

Without the first-order approximation, for the scheme's own bed momentum (thesis eq. 6.4 in the
discharge velocity, linear drag only: ``dv/dt = -(n / rho) grad P - D v``, ``D = nu n / K_p``, so
``v = -n grad P / (rho (D - i omega))``), the potential flow above and the harmonic pore pressure
below match at the bed's top in pressure and normal flux, and the clear water's surface condition
gives the dispersion relation

    omega^2 = g k (T + eps) / (1 + eps T),   T = tanh(kh),
    eps = -i omega n tanh(k hp) / (D - i omega)                                        (1')

for complex ``omega`` (:func:`darcy_wave_mode`); its first order in ``eps`` is (1). For the
thesis's bed under 0.2 m of water it takes 1 % (mode k = pi /m) to 14 % (k = 4 pi /m) off (1),
mostly the pore water's inertia.

A solitary wave ``eta = H sech^2(kappa x)``, ``kappa = sqrt(3 H / (4 h^3))``, carries
``E = rho g int eta^2 dx = (4/3) rho g H^2 / kappa`` (kinetic = potential) and loses, by (1)
over its spectrum (Parseval; ``eta_hat(k) = pi k H / (kappa^2 sinh(pi k / (2 kappa)))``),

    D = (rho g / pi) int_0^inf K_h k tanh(k hp) / cosh^2(kh) |eta_hat(k)|^2 dk.

Slowly varying (adiabatic, as Packwood & Peregrine 1980 treat it), ``dE/dH = 2 rho g H / kappa``
and the crest travels at ``c``, so ``dH/dx = -D kappa / (2 rho g H c)``. With the long-wave
dissipation ``D = rho g K_h hp int eta_x^2 dx = (16/15) rho g K_h hp H^2 kappa`` this integrates to

    H / H_i = 1 / (1 + 0.4 K_h hp H_i x / (c h^3)),                                 (2)

the Packwood & Peregrine (1980) attenuation as the thesis reads it (eq. 6.11-6.14,
``../shared/reference/FORMULAS.md``: ``C_s = 0.4 K_h hp / (C_0 h0)``, ``c = C_0``). So (2) is the
thin-bed, long-wave limit of (1). A solitary wave is not long on a deep bed: for the thesis's
porous bed (``h0 = hp = 0.4 m``, ``H_i = 0.11 m``, ``kappa h0 = 0.45``) the finite depths of
(1) take 42 % off the dissipation of (2) at ``H_i``, and :func:`solitary_attenuation` gives
0.789 at 36 m where (2) gives 0.694. This derivation is ispher's (docs/porous.md), not a
published curve; the sloshing check of (1) is ``tools/porous_sloshing.py``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad, solve_ivp

from ispher.waves.solitary import wave_number

G = 9.81


def darcy_damping_rate(k: float, *, depth: float, bed_depth: float, conductivity: float) -> float:
    """Amplitude decay rate (1/s) of a wave of wavenumber ``k`` over a Darcy bed, eq. (1) above."""
    return conductivity * k * math.tanh(k * bed_depth) / (2.0 * math.cosh(k * depth) ** 2)


def darcy_wave_mode(k: float, *, depth: float, bed_depth: float, porosity: float, permeability: float,
                    viscosity: float = 1e-6, g: float = G) -> tuple[float, float]:
    """``(frequency in Hz, amplitude decay rate in 1/s)`` of the wave of wavenumber ``k`` over a bed
    whose pore water obeys the linear part of thesis eq. 6.4: the root of eq. (1') above by Newton's
    method from the undamped mode."""
    t = math.tanh(k * depth)
    tp = math.tanh(k * bed_depth)
    drag = viscosity * porosity / permeability

    def residual(w):
        eps = -1j * w * porosity * tp / (drag - 1j * w)
        return w * w - g * k * (t + eps) / (1.0 + eps * t)

    w = complex(math.sqrt(g * k * t), 0.0)
    for _ in range(60):
        f = residual(w)
        step = 1e-7 * abs(w)
        dw = f / ((residual(w + step) - f) / step)
        w -= dw
        if abs(dw) < 1e-13 * abs(w):
            break
    else:
        raise ArithmeticError(f"darcy_wave_mode: no root for k = {k} /m")
    return w.real / (2.0 * math.pi), -w.imag


def soliton_celerity(height: float, depth: float, g: float = G) -> float:
    """``C_0 = sqrt(g h) (1 + H / (2h))`` (thesis 6.13, as FORMULAS.md reads it)."""
    return math.sqrt(g * depth) * (1.0 + height / (2.0 * depth))


def packwood_peregrine(x, *, hi: float, h0: float, hp: float, conductivity: float, g: float = G):
    """``H / H_i = 1 / (1 + C_s H_i x / h0^2)``, ``C_s = 0.4 K_h hp / (C_0 h0)`` (thesis 6.11-6.14 as
    FORMULAS.md reads it; Packwood & Peregrine 1980): the thin-bed, long-wave limit, eq. (2)."""
    cs = 0.4 * conductivity * hp / (soliton_celerity(hi, h0, g) * h0)
    return 1.0 / (1.0 + cs * hi * np.asarray(x, float) / h0 ** 2)


def soliton_energy(height: float, depth: float) -> float:
    """``E / (rho g)`` (m^3) of the solitary wave of ``height`` on ``depth``: ``int eta^2 dx =
    (4/3) H^2 / kappa``, kinetic and potential energy together (module docstring)."""
    kappa = wave_number(height, depth)
    return 4.0 * height * height / (3.0 * kappa)


def soliton_dissipation(height: float, *, depth: float, bed_depth: float, conductivity: float,
                        long_wave: bool = False) -> float:
    """``D / (rho g)`` (m^3/s) of a solitary wave of ``height`` by eq. (1) over its spectrum;
    ``long_wave`` uses ``K_h hp k^2`` (the thin-bed limit) instead."""
    kappa = wave_number(height, depth)

    def spectrum(k):
        z = math.pi * k / (2.0 * kappa)
        return (math.pi * k * height / (kappa ** 2 * math.sinh(z))) ** 2 if z > 1e-12 else (2.0 * height / kappa) ** 2

    def integrand(k):
        rate2 = (conductivity * bed_depth * k * k if long_wave
                 else 2.0 * darcy_damping_rate(k, depth=depth, bed_depth=bed_depth, conductivity=conductivity))
        return rate2 * spectrum(k)

    upper = 60.0 * kappa  # the spectrum falls as exp(-pi k / kappa)
    value, _ = quad(integrand, 0.0, upper, limit=200)
    return value / math.pi


def solitary_attenuation(x, *, hi: float, h0: float, hp: float, conductivity: float, g: float = G,
                         long_wave: bool = False):
    """``H / H_i`` after the distances ``x`` (m) over the bed: the adiabatic energy balance of the
    module docstring with the finite-depth dissipation of eq. (1) (``long_wave``: the thin-bed
    limit, which reproduces :func:`packwood_peregrine`). The crest speed is ``C_0(H_i)``, as in (2)."""
    c0 = soliton_celerity(hi, h0, g)

    def slope(_x, y):
        h = max(float(y[0]), 1e-9)
        kappa = wave_number(h, h0)
        d = soliton_dissipation(h, depth=h0, bed_depth=hp, conductivity=conductivity, long_wave=long_wave)
        return [-d * kappa / (2.0 * h * c0)]

    xs = np.atleast_1d(np.asarray(x, float))
    order = np.argsort(xs)
    sol = solve_ivp(slope, (0.0, float(xs.max()) if xs.size else 0.0), [hi], t_eval=xs[order],
                    rtol=1e-8, atol=1e-12)
    out = np.empty_like(xs)
    out[order] = sol.y[0] / hi
    return out if np.ndim(x) else float(out[0])
