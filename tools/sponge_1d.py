"""Linear shallow-water model of cases/solitary_absorbing.yaml, to design a sponge before any SPH run.

    python tools/sponge_1d.py [--length 3.0] [--sigma-max 5.0] [--power 2] [--end 9.0]
                              [--thesis-dt 1.24e-3]

eta_t + d u_x = 0, u_t + g eta_x = -sigma(x) u on a staggered grid (dx = 2.5 mm), closed
ends, the tank [0, 3.45 m + L_d], the initial wave A sech^2(k (x - 1.05)) with u = c0 eta / d
(right-going), G_ref at 2.25 m. sigma is the sponge's sigma_max (s/L_d)^power, or with
``--thesis-dt`` the rate -ln f / dt of the thesis's factor f = 1 - exp(-2 (L_d - s)) applied
every step of dt. Prints the same measures as ``validate_solitary.py --reflection`` (no
particle noise here, so no smoothing and no reference run): the reflected crest above its
running mean over 12/(kc), and the largest later elevation (which holds the wave's volume
coming back, at least 2A/(k L_tank) in a closed tank). Non-dispersive and linear: it
predicts reflection from the rate's profile, not the SPH answer (docs/validation.md has both).
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ispher.waves.gauges import crest, reflected_crest, reflected_height  # noqa: E402

G, D, A, X0, XG, XZ = 9.81, 0.15, 0.03, 1.05, 2.25, 3.45


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--length", type=float, default=3.0, help="zone length L_d (m)")
    ap.add_argument("--sigma-max", type=float, default=5.0, help="sponge rate at the end wall (1/s)")
    ap.add_argument("--power", type=float, default=2.0)
    ap.add_argument("--end", type=float, default=None, help="record length (s); default: the end wall's echo")
    ap.add_argument("--thesis-dt", type=float, default=None, help="the thesis form, f every step of this dt")
    ap.add_argument("--dx", type=float, default=0.0025)
    a = ap.parse_args()
    L, dx = a.length, a.dx
    k, c, c0 = math.sqrt(3 * A / (4 * D**3)), math.sqrt(G * (D + A)), math.sqrt(G * D)
    tank = XZ + L
    end = a.end or (XG - X0) / c + 2 * (tank - XG) / c0 + 4.0 / (k * c)
    n = int(round(tank / dx))
    xc, xf = (np.arange(n) + 0.5) * dx, np.arange(n + 1) * dx

    def rate(x):
        s = np.clip(x - XZ, 0.0, L)
        if a.thesis_dt:
            f = np.maximum(1.0 - np.exp(-2.0 * (L - s)), 1e-300)
            r = -np.log(f) / a.thesis_dt
        else:
            r = a.sigma_max * (s / L) ** a.power
        return np.where(x >= XZ, r, 0.0)
    eta = A / np.cosh(k * (xc - X0)) ** 2
    u = c0 * A / np.cosh(k * (xf - X0)) ** 2 / D
    u[0] = u[-1] = 0.0
    damp = rate(xf)
    dt = 0.4 * dx / c0
    ig = int(XG / dx)
    ts, es = [], []
    for i in range(int(end / dt)):
        u[1:-1] -= dt * G * (eta[1:] - eta[:-1]) / dx
        u *= np.exp(-damp * dt)
        eta -= dt * D * (u[1:] - u[:-1]) / dx
        ts.append((i + 1) * dt)
        es.append(eta[ig])
    t, e = np.array(ts), np.array(es)
    tc, hc = crest(t, e, t_max=(XG - X0) / c + 1.5 / (k * c))
    hw, tw = reflected_crest(t, e, t_incident=tc, t_after=3 / (k * c), window=12 / (k * c))
    hr = reflected_height(t, e, t_incident=tc, t_after=3 / (k * c))
    form = (f"thesis f every {a.thesis_dt:g} s" if a.thesis_dt else
            f"sponge sigma_max = {a.sigma_max:g} 1/s power = {a.power:g}")
    print(f"zone L = {L} m ({L / D:.0f} d), {form}, tank {tank:.2f} m, record {end:.2f} s: reflected crest "
          f"{100 * hw / hc:.1f} % at {tw:.2f} s; largest later elevation {100 * hr / hc:.1f} % "
          f"(closed-tank rise {100 * 2 / (k * tank):.1f} %)")


if __name__ == "__main__":
    main()
