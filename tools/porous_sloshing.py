"""Damping of a standing wave over a porous bed against linear Darcy theory (issue 5).

    python tools/porous_sloshing.py --linear [--spacing 0.02] [--modes 4] [--cf-off] [--storage]
    python tools/porous_sloshing.py [--spacing 0.02] [--end 8] [--amplitude 0.01] [--cf-off]
                                    [--only bed|control] [--peaks] [--set KEY=VALUE ...]

A closed tank of length L (default 1 m) holds clear water of depth h over a porous bed of depth
hp (0.2 m each; n = 0.39, d50 = 0.55 cm as the thesis's porous bed) on an impermeable floor. Its
sloshing mode n (k = n pi / L) loses amplitude at gamma(k) = K_h k tanh(k hp) / (2 cosh^2(kh)),
K_h = K_p g / nu (``ispher.porous.wave_damping``, which has the derivation). ``--cf-off`` sets
C_f to 1e-9, so that only the Darcy term acts, as in the theory.

Two tanks each time: over the bed, and a control with the same clear water on a solid floor
(no bed), whose damping is the numerics' own; the bed's damping is the difference.

``--linear``: no time integration. The Jacobian of one step about the tank at rest
(``ispher.linear_stability``) and, for modes 1..N, its eigenvalue nearest the linear mode's
frequency (``mode_near``): a table of frequencies, rates and bed damping over theory.
About 15 s at D0 = 0.04 m, 1 min at 0.025 m, 15 min at 0.0133 m on one thread.

Otherwise: mode 1 is started as the linear mode's velocity field in the clear water (the bed
at rest) with amplitude ``--amplitude`` and left to ring to ``--end``. The amplitude is the
projection of the clear-water velocity on the mode's, read at its extremes and fitted as a
log-linear decay after the first period. ``--set KEY=VALUE`` overrides a case key of both tanks
(e.g. ``shifting.velocity=1``). About 50-80 s per tank at D0 = 0.02 m, one thread.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from ispher.porous.wave_damping import darcy_damping_rate, darcy_wave_mode  # noqa: E402

G = 9.81


def case_dict(*, spacing, length, depth, bed, end, cf_off, sets=(), porous=True, storage=False):
    """The tank: clear water of ``depth`` over a bed of ``bed`` (porous=False: on a solid floor), with the
    ``--set`` overrides ``sets`` (``storage``: the bed with ``porous.storage``)."""
    floor = bed if porous else 0.0
    data = {
        "name": "porous_sloshing" if porous else "sloshing_control",
        "particles": {"spacing": spacing},
        "geometry": {"tank": {"length": length, "height": floor + 2.0 * depth},
                     "fluid_blocks": [{"origin": [0.0, 0.0], "size": [length, floor + depth]}]},
        "ppe": {"alpha": 0.05},
        "time": {"end": end},
        "output": {"interval": end, "format": "none"},
    }
    if porous:
        zone = {"name": "bed", "polygon": [[0.0, 0.0], [length, 0.0], [length, bed], [0.0, bed]],
                "porosity": 0.39, "d50": 0.0055}
        if cf_off:
            from ispher.porous.properties import mcdougal_permeability
            zone = {**zone, "permeability": mcdougal_permeability(0.0055, 0.39), "cf": 1e-9}
        data["porous"] = {"zones": [zone], "storage": storage}
    from ispher.case import apply_overrides
    return apply_overrides(data, list(sets), source="--set") if sets else data


def ring(data, *, amplitude, depth, floor):
    """Run the tank with mode 1 started at ``amplitude``. Returns the rows (t, modal velocity amplitude
    over its initial value), the run's result, its wall time and omega."""
    from ispher.case import case_from_dict
    from ispher.simulation import Simulation

    case = case_from_dict(data, source=f"<{data['name']}>")
    length = case.geometry.tank.length
    k = math.pi / length
    omega = math.sqrt(G * k * math.tanh(k * depth))
    sim = Simulation(case, progress=False)
    P = sim.particles
    nf = P.n_fluid
    x = P.x[:nf]
    clear = x[:, 1] > floor
    s = np.clip(x[:, 1] - floor, 0.0, None)
    # phi = B cos(kx) cosh(k s), B = a omega / (k sinh kh): the surface rises at a omega cos(kx)
    b = amplitude * omega / (k * math.sinh(k * depth))
    mode = np.zeros((nf, 2))
    mode[:, 0] = -b * k * np.sin(k * x[:, 0]) * np.cosh(k * s)
    mode[:, 1] = b * k * np.cos(k * x[:, 0]) * np.sinh(k * s)
    mode[~clear] = 0.0
    P.u[:nf] = mode
    rows = []

    def sample(sim_, _report):
        Pn = sim_.particles
        xn, un = Pn.x[:nf], Pn.u[:nf]
        sn = xn[:, 1] - floor
        w = sn > 0.0
        mx = -np.sin(k * xn[w, 0]) * np.cosh(k * sn[w])
        my = np.cos(k * xn[w, 0]) * np.sinh(k * sn[w])
        proj = (un[w, 0] * mx + un[w, 1] * my).sum() / (mx * mx + my * my).sum()
        rows.append((sim_.t, proj / (b * k)))

    t0 = time.perf_counter()
    res = sim.run(on_step=[sample])
    wall = time.perf_counter() - t0
    return np.asarray(rows), res, wall, omega


def decay_rate(rows, omega, skip_periods=1.0):
    """(rate, period, extremes): a damped cosine ``A exp(-rate t) cos(w t + phi) + c`` fitted by least
    squares to every sample after ``skip_periods`` periods (the fit uses the whole record, not only
    its extremes, so particle noise averages out); the |A| extremes are returned for display."""
    from scipy.optimize import curve_fit

    t, a = rows[:, 0], rows[:, 1]
    period = 2.0 * math.pi / omega
    late = t > skip_periods * period
    peaks = [(t[j], abs(a[j])) for j in range(1, len(a) - 1)
             if late[j] and abs(a[j]) >= abs(a[j - 1]) and abs(a[j]) > abs(a[j + 1])]
    kept = []
    for tp, ap_ in peaks:  # one extreme per half period
        if not kept or tp - kept[-1][0] > 0.3 * period:
            kept.append((tp, ap_))

    def model(tt, amp, rate, w, phi, c):
        return amp * np.exp(-rate * tt) * np.cos(w * tt + phi) + c

    amp0 = float(np.max(np.abs(a[late])))
    best = None
    for phi in np.linspace(0.0, 2.0 * math.pi, 8, endpoint=False):  # the phase is not known a priori
        try:
            fit, _ = curve_fit(model, t[late], a[late], p0=(amp0, 0.0, omega, phi, 0.0), maxfev=20000)
        except RuntimeError:
            continue
        err = float(np.sum((model(t[late], *fit) - a[late]) ** 2))
        if best is None or err < best[0]:
            best = (err, fit)
    rate, w = (best[1][1], best[1][2]) if best is not None else (float("nan"), float("nan"))
    return float(rate), 2.0 * math.pi / abs(w), np.asarray(kept)


def modal_rates(data, *, modes, depth):
    """Growth rates (1/s) of the step's linearised sloshing modes 1..``modes`` about the tank at rest
    (ispher.linear_stability.mode_near). Returns [(n, theory f, found f, rate)] and the wall time."""
    from ispher.case import case_from_dict
    from ispher.linear_stability import mode_near, step_jacobian, tight_simulation

    case = case_from_dict(data, source=f"<{data['name']}>")
    t0 = time.perf_counter()
    J, dt, _ = step_jacobian(tight_simulation(case))
    length = case.geometry.tank.length
    out = []
    for n in range(1, modes + 1):
        k = n * math.pi / length
        f = math.sqrt(G * k * math.tanh(k * depth)) / (2.0 * math.pi)
        out.append((n, f, *mode_near(J, dt, f)))
    return out, time.perf_counter() - t0


def theory(common, n):
    """Mode ``n`` over the bed of ``case_dict(**common)``: (K_h, first-order rate (1), frequency and
    rate of the dispersion relation (1')), from the resolved case's K_p and porosity."""
    from ispher.case import case_from_dict
    from ispher.porous.properties import hydraulic_conductivity

    case = case_from_dict(case_dict(porous=True, **common), source="<bed>")
    zone = case.porous.zones[0]
    kh = hydraulic_conductivity(zone.permeability, case.fluid.viscosity, G)
    k = n * math.pi / common["length"]
    first = darcy_damping_rate(k, depth=common["depth"], bed_depth=common["bed"], conductivity=kh)
    f_exact, exact = darcy_wave_mode(k, depth=common["depth"], bed_depth=common["bed"], porosity=zone.porosity,
                                     permeability=zone.permeability, viscosity=case.fluid.viscosity)
    return kh, first, f_exact, exact


def linear_check(args, common):
    """``--linear``: bed minus control damping of modes 1..N against eq. (1'), no time integration."""
    rates = {}
    for porous in (True, False):
        data = case_dict(porous=porous, **common)
        rates[porous], wall = modal_rates(data, modes=args.modes, depth=args.depth)
        print(f"{data['name']}: Jacobian and modes in {wall:.0f} s")
    print(f"D0 = {args.spacing} m ({args.depth / args.spacing:.0f} particles over h), "
          f"K_h = {theory(common, 1)[0]:.4f} m/s\n"
          "| mode | f theory (1') / bed / control (Hz) | rate bed / control (1/s) | bed damping (1/s) | "
          "theory (1) / (1') (1/s) | bed damping / (1') |\n|---|---|---|---|---|---|")
    for (n, _, fb, rb), (_, _, fc, rc) in zip(rates[True], rates[False]):
        _, first, f_exact, exact = theory(common, n)
        print(f"| {n} | {f_exact:.4f} / {fb:.4f} / {fc:.4f} | {rb:+.4f} / {rc:+.4f} | {rc - rb:.4f} | "
              f"{first:.4f} / {exact:.4f} | {(rc - rb) / exact:.3f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spacing", type=float, default=0.02)
    ap.add_argument("--length", type=float, default=1.0)
    ap.add_argument("--depth", type=float, default=0.2, help="clear water depth h (m)")
    ap.add_argument("--bed", type=float, default=0.2, help="porous bed depth hp (m)")
    ap.add_argument("--amplitude", type=float, default=0.01, help="initial mode amplitude a (m)")
    ap.add_argument("--end", type=float, default=8.0)
    ap.add_argument("--cf-off", action="store_true", help="C_f = 1e-9: Darcy drag only, as the theory")
    ap.add_argument("--peaks", action="store_true", help="print every extreme (t, |A|)")
    ap.add_argument("--linear", action="store_true",
                    help="no run: the linearised step's modal damping (bed minus control) against theory")
    ap.add_argument("--modes", type=int, default=4, help="--linear: modes 1..N")
    ap.add_argument("--only", choices=("bed", "control"), help="run one of the two tanks")
    ap.add_argument("--storage", action="store_true", help="the bed with storage porosity (porous.storage)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override for both tanks (e.g. shifting.velocity=1)")
    args = ap.parse_args(argv)

    common = dict(spacing=args.spacing, length=args.length, depth=args.depth, bed=args.bed, end=args.end,
                  cf_off=args.cf_off, sets=tuple(args.sets), storage=args.storage)
    if args.linear:
        linear_check(args, common)
        return
    out = {}
    for porous in (True, False):
        if args.only and porous != (args.only == "bed"):
            continue
        data = case_dict(porous=porous, **common)
        rows, res, wall, omega = ring(data, amplitude=args.amplitude, depth=args.depth,
                                      floor=args.bed if porous else 0.0)
        rate, period, peaks = decay_rate(rows, omega)
        out[porous] = rate
        if args.peaks:
            print("  extremes:", " ".join(f"{tp:.2f}:{ap_:.4f}" for tp, ap_ in peaks))
        print(f"{data['name']}: status {res.status}, {len(rows)} steps, {wall:.0f} s wall; "
              f"{len(peaks)} extremes, decay {rate:.4f} /s, period {period:.3f} s "
              f"(linear theory {2 * math.pi / omega:.3f} s); amplitude {peaks[0, 1]:.3f} -> {peaks[-1, 1]:.3f}")
    if args.only:
        return
    kh, first, _, exact = theory(common, 1)
    bed = out[True] - out[False]
    print(f"bed damping (bed run minus control): {bed:.4f} /s; Darcy theory (K_h = {kh:.4f} m/s, "
          f"k = {math.pi / args.length:.3f} /m): {exact:.4f} /s by the dispersion relation (first order "
          f"{first:.4f}); ratio {bed / exact:.3f}")


if __name__ == "__main__":
    main()
