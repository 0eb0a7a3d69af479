"""Solitary wave on a flat bed: celerity, height loss, absorbing-zone reflection, Goring paddle.

    python tools/validate_solitary.py [--out out/validate_solitary] [--set KEY=VALUE ...] [--no-run]
    python tools/validate_solitary.py --reflection [--baseline]   (cases/solitary_absorbing.yaml)
    python tools/validate_solitary.py --reflection --paddle       (cases/solitary_absorbing_paddle.yaml)
    python tools/validate_solitary.py --reflection --absorber     (cases/solitary_absorbing_wall.yaml)
    python tools/validate_solitary.py --paddle                    (cases/solitary_paddle.yaml)
    python tools/validate_solitary.py --paddle --travel           (cases/solitary_paddle_travel.yaml)

Flat bed (cases/solitary_flat.yaml, A/d = 0.2): the crest arrival time at gauges
G2..G10 (2 d .. 10 d from the initial crest; sub-sample parabola at the peak) gives the
celerity by a least-squares fit, compared with c = sqrt(g (d + A)) (thesis 3.24; goal
within 2 %), and the same fit from the half-height arrival times (``arrival_time``, on the
gauges whose record holds the pulse's whole upper half); the crest height at G10 against A and against G2 (goal: loss under 5 %).
``--reflection`` runs cases/solitary_absorbing.yaml (a longer channel, G_ref 8 d before
the zone) and a reference run (the same without the zone in a tank long enough that
nothing returns to G_ref before the end; kept in --reference and reused). The reflected
wave is G_ref minus the reference's G_ref, both smoothed by a Gaussian of 0.5/(kc) (the
gauge records the surface's particle noise: +-D0/3 at periods near 0.5 s with nothing
reflected); its crest above its own running mean over 12/(kc) (twice the wave's
duration), after the incident wave has gone (k c (t - t_crest) > 3), over the smoothed
incident crest is the reflection (goal under 5 %). Also printed: the largest reflected
elevation in the echo's window (from the echo of the zone's start line, at c, to that of its
end wall, at sqrt(g d), widened by 3/(kc) each way: where the incident wave's reflection
passes G_ref; later, the two runs have gone out of step and their difference holds both runs'
surface noise), the noise floor (the two
runs' difference before any reflection can arrive, the reference's own later
elevations, and this run's own), the largest reflected elevation, which holds the wave's volume returning
from the zone (a closed tank settles 2A/(k L_tank) above still water, printed, which no
zone can remove), and the first issue-4 measure (the largest raw elevation at G_ref
after the incident wave). ``--baseline``
runs the same without the absorbing zone (the end wall reflects). ``--reflection --absorber``: the paddle's
wave into the active absorbing wall of cases/solitary_absorbing_wall.yaml instead of a zone, measured the
same way against the same reference (the paddle case's: the wave at G_ref is the same until something
returns); with ``--baseline`` that wall stands still. ``--paddle``: the wave made by Goring's piston law, its height
at the gauge 5 d from the paddle against the target A (goal within 5 %) and its shape
against sech^2. ``--paddle --travel``: the same paddle in a 4 m flume with gauges 2, 5, 10 and 15 d from it;
the crest height after 10 d of travel (G15d over G5d; goal: loss under 5 %) and the celerity over G5d..G15d
from the crest times and from the half-height arrival times (goal within 2 % of sqrt(g (d + A))), on a
clean wave (the stacked start's crest breathes by about +-10 % of A). Writes PNGs into --out. Nothing here
is tuned to pass.
"""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import run_case  # noqa: E402


def load(out):
    s = json.loads((out / "summary.json").read_text())
    data = np.genfromtxt(out / "probes.csv", delimiter=",", names=True)
    return s, data


def plot(path, t, series, theory, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4))
    for (name, eta), (tt, th) in zip(series, theory):
        line, = ax.plot(t, eta, label=name)
        if th is not None:
            ax.plot(tt, th, "--", color=line.get_color(), lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("eta (m)")
    ax.set_title(title + " (dashed: A sech^2 at the measured crest time)")
    ax.legend(fontsize=7, ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def flat(args, out):
    from ispher.case import load_case
    from ispher.waves.gauges import arrival_time, celerity_fit, crest
    from ispher.waves.solitary import celerity, wave_number

    case_file = ROOT / "cases" / "solitary_flat.yaml"
    case = load_case(case_file, overrides=args.set)
    sol = case.waves.solitary
    A, d, g = sol.amplitude, sol.depth, float(np.linalg.norm(case.fluid.gravity))
    c_th, k = celerity(A, d, g), wave_number(A, d)
    if not args.no_run:
        run_case(case_file, out, args.set)
    s, data = load(out)
    gauges = {p.name: p.x for p in case.probes if p.type == "gauge" and p.name.startswith("G") and p.name[1:].isdigit()}
    t = data["t"]
    print(f"status {s['status']}  steps {s['n_steps']}  wall {s['wall_time_s']:.1f} s  fluid {s['n_fluid']}  "
          f"boundary {s['n_boundary']}  D0 = {case.particles.spacing} m  d/D0 = {d / case.particles.spacing:.1f}")
    rows = []
    for name, x in gauges.items():
        # the incident crest: expected at (x - x0)/c; look within half a wave period of it
        t_exp = (x - sol.crest_x) / c_th
        tc, hc = crest(t, data[name], t_min=t_exp - 1.5 / (k * c_th), t_max=t_exp + 1.5 / (k * c_th))
        rows.append((name, x, tc, hc))
        print(f"  {name:4s} x = {x:6.3f} m  crest at {tc:7.4f} s (theory {t_exp:7.4f} s)  height {hc:.5f} m "
              f"= {hc / A:.4f} A")
    fit = [r for r in rows if r[1] - sol.crest_x >= 2 * d - 1e-9]
    c_num = celerity_fit([r[1] for r in fit], [r[2] for r in fit])
    print(f"celerity (fit over {', '.join(r[0] for r in fit)}): {c_num:.4f} m/s vs sqrt(g(d+A)) = {c_th:.4f} m/s: "
          f"{100 * (c_num - c_th) / c_th:+.2f} %  (goal within 2 %)")
    # the same from the half-height centroids (robust to a flat, breathing crest), on the gauges whose
    # record holds the pulse's whole upper half
    arrivals = []
    for name, x, _, _ in fit:
        t_exp = (x - sol.crest_x) / c_th
        try:
            arrivals.append((name, x, arrival_time(t, data[name], t_min=t_exp - 1.5 / (k * c_th),
                                                   t_max=t_exp + 1.5 / (k * c_th))))
        except ValueError:
            pass  # the upper half runs past the record's start or end
    if len(arrivals) >= 3:
        c_arr = celerity_fit([a[1] for a in arrivals], [a[2] for a in arrivals])
        print(f"celerity from half-height arrival times (fit over {', '.join(a[0] for a in arrivals)}): "
              f"{c_arr:.4f} m/s: {100 * (c_arr - c_th) / c_th:+.2f} %")
    first, last = fit[0], rows[-1]
    print(f"crest height at {last[0]} ({(last[1] - sol.crest_x) / d:.0f} d of travel): {last[3]:.5f} m, "
          f"{100 * (last[3] - A) / A:+.2f} % vs A, {100 * (last[3] - first[3]) / first[3]:+.2f} % vs {first[0]}  "
          f"(goal: loss under 5 %)")
    theory = [(t, A / np.cosh(k * c_th * (t - r[2])) ** 2) for r in rows]
    plot(out / "gauges.png", t, [(r[0], data[r[0]]) for r in rows], theory,
         f"solitary wave A/d = {A / d:.2f}, D0 = {case.particles.spacing} m")
    return case, rows


def extended(case, length, absorber_wall=None):
    """--set overrides that lengthen the tank (and the fluid blocks reaching its far end) to ``length``.
    An absorbing wall (named ``absorber_wall``) goes: the fluid blocks ending at its face reach the new far end."""
    sets = [f"geometry.tank.length={length!r}"]
    if absorber_wall is not None:
        kept = [w for w in case.geometry.walls if w.name != absorber_wall]
        sets += ["waves.absorber=null", "geometry.walls=" + json.dumps(
            [{"name": w.name, "points": [list(p) for p in w.points]} for w in kept])]
    for i, b in far_blocks(case, absorber_wall):
        sets.append(f"geometry.fluid_blocks.{i}.size=[{length - b.origin[0]!r},{b.size[1]!r}]")
    return sets


def far_blocks(case, absorber_wall=None):
    """``(index, block)`` of the fluid blocks that end at the tank's far end or at the absorbing wall's face."""
    tank = case.geometry.tank
    if tank is None:
        raise SystemExit("--reflection needs a case with geometry.tank (the reference run lengthens it)")
    ends = [tank.length] + ([wall_line(case, absorber_wall)] if absorber_wall is not None else [])
    return [(i, b) for i, b in enumerate(case.geometry.fluid_blocks)
            if any(abs(b.origin[0] + b.size[0] - e) < 1e-9 for e in ends)]


def wall_line(case, name) -> float:
    """x (m) of the first point of the wall ``name`` (a piston's initial position)."""
    return next(w for w in case.geometry.walls if w.name == name).points[0][0]


def paddle_line(case) -> float:
    """x (m) of the paddle wall's initial position."""
    return wall_line(case, case.waves.paddle.wall)


def source_wave(case):
    """``(A, d, x_crest)`` of a case's solitary wave: its crest at ``x_crest + c t``. The stacked start's
    crest is at ``crest_x`` at t = 0. Goring's paddle (``ispher.waves.paddle.GoringMotion``) makes
    ``A sech^2(k (c t - (x - x_paddle) - lambda))``, ``k lambda = arccosh(1/sqrt(start_ratio))``: the crest of
    a wave that would have stood at ``x_paddle - lambda`` at t = 0."""
    from ispher.waves.solitary import wave_number

    if case.waves.solitary is not None:
        sol = case.waves.solitary
        return sol.amplitude, sol.depth, sol.crest_x
    gor = case.waves.paddle.goring
    lam = math.acosh(1.0 / math.sqrt(gor.start_ratio)) / wave_number(gor.amplitude, gor.depth)
    return gor.amplitude, gor.depth, paddle_line(case) - lam


def reflection(args, out, baseline):
    from ispher.case import load_case
    from ispher.case.schema import wall_polylines
    from ispher.waves.gauges import crest, reflected_crest, reflected_height, smooth
    from ispher.waves.solitary import celerity, wave_number

    case_file = ROOT / "cases" / ("solitary_absorbing_wall.yaml" if args.absorber else
                                  "solitary_absorbing_paddle.yaml" if args.paddle else "solitary_absorbing.yaml")
    sets = list(args.set) + ((["waves.absorber=null"] if args.absorber else ["waves.absorbing=[]"]) if baseline
                             else [])
    case = load_case(case_file, overrides=sets)
    # the absorbing wall (held still by --baseline) and the dry tank behind it go from the reference
    absorber_wall = load_case(case_file, overrides=list(args.set)).waves.absorber.wall if args.absorber else None
    A, d, crest_x = source_wave(case)
    g = float(np.linalg.norm(case.fluid.gravity))
    c, k = celerity(A, d, g), wave_number(A, d)
    c0 = math.sqrt(g * d)
    ref = next(p for p in case.probes if p.name == "G_ref")
    t_inc = (ref.x - crest_x) / c
    xs = np.concatenate([pts[:, 0] for _, pts in wall_polylines(case)])
    # the flume ends at its absorbing wall, if it has one (the dry tank behind it holds its stroke)
    x_far = wall_line(case, absorber_wall) if args.absorber else float(xs.max())
    tank = float(x_far - xs.min())
    t_end = case.time.end
    # the reference: no zone, the tank long enough that its far end's echo reaches G_ref after t_end
    d0 = case.particles.spacing
    # the echo's front (3/k ahead of its crest, where eta = 1 % of A) at the celerity c (the
    # fastest) reaches G_ref after t_end: 2 (x_far - x_g) - 3/k >= c (t_end - t_inc)
    need = ref.x + (c * (t_end - t_inc) + 3.0 / k) / 2.0
    # the fluid block that reaches the far end keeps a whole number of columns there: at d/10 a tank of 7.62 m
    # left 501.33 columns after the paddle (x = 0.1 m), a third of a cell of gap and a cut floor cell at the end
    # wall, whose start-up disturbance reached G_ref at 4-5 s as a 2.6 mm trough, inside the echo's window
    x0 = min((b.origin[0] for _, b in far_blocks(case, absorber_wall)), default=float(xs.min()))
    length_ref = x0 + math.ceil((need - x0) / d0 - 1e-9) * d0 - float(xs.min())
    ref_sets = [x for x in args.set if not x.startswith("waves.absorb")] + ["waves.absorbing=[]"] + \
        extended(case, length_ref, absorber_wall)
    ref_out = Path(args.reference) if args.reference else \
        ROOT / "out" / ("validate_solitary_reflection_reference" + ("_paddle" if args.paddle or args.absorber else ""))
    ref_out.mkdir(parents=True, exist_ok=True)
    if not args.no_run:
        run_case(case_file, out, sets)
    if not (ref_out / "summary.json").exists() or args.rerun_reference:
        if args.no_run:
            raise SystemExit(f"no reference run in {ref_out}; run without --no-run")
        run_case(case_file, ref_out, ref_sets)
    s, data = load(out)
    s_ref, data_ref = load(ref_out)
    from ispher.case import load_case as _load
    case_ref = _load(ref_out / "case.yaml")
    xs_ref = np.concatenate([pts[:, 0] for _, pts in wall_polylines(case_ref)])
    if case_ref.waves is not None and (case_ref.waves.absorbing or case_ref.waves.absorber is not None):
        raise SystemExit(f"the reference in {ref_out} has an absorbing zone: --rerun-reference")
    if float(xs_ref.max()) < need - 1e-9:
        print(f"WARNING: the reference's tank ends at {xs_ref.max():.3f} m, short of {need:.3f} m: the front of "
              f"its own end wall's echo may reach G_ref before {t_end} s (--rerun-reference)")
    length_ref = float(xs_ref.max() - xs_ref.min())
    if s_ref["t_end"] < s["t_end"] - 1e-6 or s_ref["n_steps"] < 1:
        raise SystemExit(f"the reference in {ref_out} ends at {s_ref['t_end']} s, before the run ({s['t_end']} s): "
                         "--rerun-reference")
    t_raw, eta_raw = data["t"], data["G_ref"]
    tc_raw, hc_raw = crest(t_raw, eta_raw, t_max=t_inc + 1.5 / (k * c))
    # the same Gaussian smoothing (sigma 0.5/(kc)) of both records takes the gauge's particle noise
    sig_t = 0.5 / (k * c)
    t, eta = smooth(t_raw, eta_raw, sigma=sig_t)
    _, eta_ref = smooth(t, np.interp(t, data_ref["t"], data_ref["G_ref"]), sigma=sig_t, dt=t[1] - t[0])
    r = eta - eta_ref  # what the zone (and the end wall behind it) sent back
    tc, hc = crest(t, eta, t_max=t_inc + 1.5 / (k * c))
    after = 3.0 / (k * c)  # the incident wave's elevation has fallen to 1 % of A (k c |t - tc| = 3)
    x0 = min((float(xs.max()) - z.length for z in case.waves.absorbing if z.side == "right"), default=x_far)
    t_first = tc + 2.0 * (x0 - ref.x) / c - after  # the earliest a reflection can reach G_ref
    early = t < t_first
    window = 12.0 / (k * c)  # twice the wave's duration 6/(kc)
    hw, tw = reflected_crest(t, r, t_incident=tc, t_after=after, window=window)
    hr = reflected_height(t, r, t_incident=tc, t_after=after)
    h_noise = reflected_height(t, eta_ref, t_incident=tc, t_after=after)  # the reference: nothing comes back
    h_old = reflected_height(t_raw, eta_raw, t_incident=tc_raw, t_after=after)
    rise = 2.0 * A / k / tank  # the wave's volume 2A/k spread over the closed tank
    t_echo = tc + 2.0 * (x_far - ref.x) / c0 + after  # the end wall's echo has passed G_ref
    # the echo's window: where what the absorber sends back of the incident wave passes G_ref, from
    # the echo of the zone's start line (at c, the fastest) to that of its end wall (at sqrt(g d), the
    # slowest), widened by the pulse's half-length 3/(kc); for an absorbing wall start and end are its face
    win = (t_first, tc + 2.0 * (x_far - ref.x) / c0 + after)
    in_win = (t >= win[0]) & (t <= win[1])
    h_win = float(r[in_win].max()) if in_win.any() else float("nan")
    t_win = float(t[in_win][np.argmax(r[in_win])]) if in_win.any() else float("nan")
    h_own = reflected_height(t, eta, t_incident=tc, t_after=after)  # this run's own later elevations

    def describe(z):
        if z.form == "sponge":
            return f"{z.side} L = {z.length} m sponge sigma_max = {z.sigma_max} 1/s power = {z.power}"
        return (f"{z.side} L = {z.length} m thesis beta = {z.beta} 1/m" +
                (f" period = {z.period} s" if z.period is not None else " every step"))
    if args.absorber:
        ab = case.waves.absorber
        what = (f"the absorbing wall at x = {x_far} m held still (a fixed end wall)" if baseline else
                f"active absorbing wall at x = {x_far} m, law {ab.law}")
    else:
        what = "no absorbing zone (end wall)" if baseline else "absorbing zone " + ", ".join(
            describe(z) for z in case.waves.absorbing)
    print(f"status {s['status']}  steps {s['n_steps']}  wall {s['wall_time_s']:.1f} s  t_end {s['t_end']:.3f} s  "
          f"fluid {s['n_fluid']}  boundary {s['n_boundary']}")
    print(f"reference (no zone, tank {length_ref:.3f} m): status {s_ref['status']}  steps {s_ref['n_steps']}  wall "
          f"{s_ref['wall_time_s']:.1f} s  fluid {s_ref['n_fluid']}  ({ref_out})")
    print(f"reflection at G_ref (x = {ref.x} m), {what}: records smoothed by a Gaussian of {sig_t:.3f} s; "
          f"incident crest {hc:.5f} m at {tc:.3f} s (raw {hc_raw:.5f} m); reflected = eta - eta_reference")
    print(f"  noise: before any reflection can arrive (t < {t_first:.2f} s) |eta - eta_reference| <= "
          f"{np.abs(r[early]).max() if early.any() else float('nan'):.5f} m; the reference's own largest later "
          f"elevation (nothing comes back there) {h_noise:.5f} m = {100 * h_noise / hc:.1f} %")
    print(f"  REFLECTED CREST (above its running mean over {window:.2f} s): {hw:.5f} m at {tw:.3f} s: "
          f"{100 * hw / hc:.1f} % of the incident height (goal under 5 %)")
    print(f"  REFLECTED, IN THE ECHO'S WINDOW ({win[0]:.2f} .. {win[1]:.2f} s, where the incident wave's echo from "
          f"the absorber passes G_ref): {h_win:.5f} m at {t_win:.3f} s: {100 * h_win / hc:.1f} % of the incident height")
    print(f"  this run's own largest later elevation: {h_own:.5f} m = {100 * h_own / hc:.1f} % (the reference's: "
          f"{100 * h_noise / hc:.1f} %)")
    print(f"  largest reflected elevation (crest plus the returning volume): {hr:.5f} m: {100 * hr / hc:.1f} %; "
          f"the closed tank of {tank:.2f} m settles {rise:.5f} m ({100 * rise / hc:.1f} %) above still water once the "
          f"wave's volume 2A/k is spread over it, which no zone can remove" +
          (" (an absorbing wall can: it makes room for it)" if args.absorber and not baseline else ""))
    if args.absorber and not baseline:
        ab = s.get("absorber") or {}
        print(f"  absorbing wall: displacement at the end {ab.get('displacement_m', float('nan')):.4f} m, largest "
              f"{ab.get('largest_displacement_m', float('nan')):.4f} m (the wave's volume over the depth, 2A/(kd) = "
              f"{2 * A / (k * d):.4f} m); stroke reached at {ab.get('stroke_reached_at_s')}")
    print(f"  (unsmoothed G_ref alone, largest later elevation over the raw incident crest: {h_old:.5f} m, "
          f"{100 * h_old / hc_raw:.1f} %; the measure of the first issue-4 runs)")
    if t[-1] < t_echo:
        print(f"  NOTE: the record ends at {t[-1]:.2f} s, before the echo of the end wall at x = {x_far} m can have "
              f"passed G_ref ({t_echo:.2f} s): reflections from deep in the zone are not in it")
    plot(out / "reflection.png", t, [("G_ref", eta), ("G_ref, reference (no zone, long tank)", eta_ref),
                                     ("reflected: difference", r)], [(t, None)] * 3, f"reflection, {what}")
    return hw / hc


def paddle(args, out):
    """Run in this process: a callback follows the paddle and counts fluid behind it."""
    from ispher.case import load_case
    from ispher.simulation import Simulation
    from ispher.waves.gauges import arrival_time, celerity_fit, crest
    from ispher.waves.solitary import celerity, wave_number

    name = "solitary_paddle_travel.yaml" if args.travel else "solitary_paddle.yaml"
    case = load_case(ROOT / "cases" / name, overrides=args.set)
    gor = case.waves.paddle.goring
    A, d, g = gor.amplitude, gor.depth, float(np.linalg.norm(case.fluid.gravity))
    c, k = celerity(A, d, g), wave_number(A, d)
    x_line = paddle_line(case)
    track = {"t": [], "X": [], "behind": []}

    def follow(sim, _report):
        w = sim.stepper.waves
        P = sim.particles
        track["t"].append(sim.t)
        track["X"].append(w.X)
        track["behind"].append(int(np.sum(P.x[:P.n_fluid, 0] < x_line + w.X)))

    sim = Simulation(case, out_dir=out, progress=False, command="tools/validate_solitary.py --paddle")
    res = sim.run(on_step=[follow])
    s = res.summary
    t = np.asarray(sim.series["t"])
    print(f"status {s['status']}  steps {s['n_steps']}  wall {s['wall_time_s']:.1f} s  fluid {s['n_fluid']}  "
          f"boundary {s['n_boundary']}  wall crossings {s['wall_crossings']}  "
          f"fluid particles behind the paddle line (max over the run) {max(track['behind'])}")
    rows = []
    for p in case.probes:
        if p.type != "gauge":
            continue
        eta = np.asarray(sim.series[p.name])
        tc, hc = crest(t, eta)
        rows.append((p.name, tc, hc, eta))
        print(f"  {p.name} ({(p.x - x_line) / d:.1f} d from the paddle): crest {hc:.5f} m at {tc:.3f} s "
              f"= {hc / A:.4f} A ({100 * (hc - A) / A:+.2f} %, goal within 5 %)")
    if args.travel:
        # 10 d of travel: from the gauge 5 d from the paddle (the wave made) to the one 15 d from it
        far = [(p.x - x_line, r) for p, r in zip((p for p in case.probes if p.type == "gauge"), rows)
               if p.x - x_line >= 5 * d - 1e-9]
        (x5, r5), (x15, r15) = far[0], far[-1]
        print(f"crest after {(x15 - x5) / d:.0f} d of travel ({r5[0]} -> {r15[0]}): {r5[2]:.5f} -> {r15[2]:.5f} m, "
              f"{100 * (r15[2] / r5[2] - 1):+.2f} % (goal: loss under 5 %)")
        xs = np.array([x for x, _ in far])
        t_crest = [r[1] for _, r in far]
        t_arr = [arrival_time(t, r[3], t_min=r[1] - 2.0 / (k * c), t_max=r[1] + 2.0 / (k * c)) for _, r in far]
        for label, times in (("crest times", t_crest), ("half-height arrival times", t_arr)):
            cf = celerity_fit(xs, times)
            print(f"celerity over {', '.join(r[0] for _, r in far)} from the {label}: {cf:.4f} m/s against "
                  f"sqrt(g (d + A)) = {c:.4f} m/s: {100 * (cf / c - 1):+.2f} % (goal within 2 %)")
    theory = [(t, A / np.cosh(k * c * (t - r[1])) ** 2) for r in rows]
    plot(out / "paddle.png", t, [(r[0], r[3]) for r in rows], theory, f"Goring paddle, target A/d = {A / d:.2f}")
    stroke = math.sqrt(16 * A * d / 3)
    print(f"paddle: moved {track['X'][-1]:.4f} m by t = {track['t'][-1]:.2f} s; stroke sqrt(16 A d / 3) = {stroke:.4f} m")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--no-run", action="store_true", help="only analyse an existing --out")
    ap.add_argument("--reflection", action="store_true")
    ap.add_argument("--baseline", action="store_true", help="with --reflection: without the absorbing zone")
    ap.add_argument("--paddle", action="store_true", help="alone: the Goring paddle's wave; with --reflection: "
                    "the paddle's wave into the zone (cases/solitary_absorbing_paddle.yaml)")
    ap.add_argument("--absorber", action="store_true", help="with --reflection: the paddle's wave into the "
                    "active absorbing wall (cases/solitary_absorbing_wall.yaml)")
    ap.add_argument("--travel", action="store_true", help="with --paddle: the 4 m flume, 10 d of travel")
    ap.add_argument("--reference", default=None, help="with --reflection: folder of the reference run (no zone, "
                    "long tank; run there if missing), default out/validate_solitary_reflection_reference")
    ap.add_argument("--rerun-reference", action="store_true")
    args = ap.parse_args()
    name = ("reflection_baseline" if args.baseline else "reflection") if args.reflection else \
        ("paddle_travel" if args.travel else "paddle") if args.paddle else "flat"
    if args.reflection and (args.paddle or args.absorber):
        name += "_absorber" if args.absorber else "_paddle"
    out = Path(args.out or ROOT / "out" / f"validate_solitary_{name}")
    out.mkdir(parents=True, exist_ok=True)
    if args.reflection:
        reflection(args, out, args.baseline)
    elif args.paddle:
        paddle(args, out)
    else:
        flat(args, out)


if __name__ == "__main__":
    main()
