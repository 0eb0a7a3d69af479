"""Porous media (issue 5): Liu et al. (1999) porous dam break, Packwood & Peregrine porous bed,
the Darcy-Forchheimer column.

    python tools/validate_porous.py --liu  [--out out/porous_liu] [--set KEY=VALUE ...] [--no-run]
    python tools/validate_porous.py --bed  [--out out/porous_bed] [--set ...] [--no-run]
                                    [--control DIR ...] [--member DIR ...] [--at 1,2,5] [--energy-from 5] [--upto 17]
                                    [--series LABEL=BED[,BED...]:CONTROL[,CONTROL...] ...]
    python tools/validate_porous.py --darcy [--set KEY=VALUE ...]
    python tools/validate_porous.py --breakwater [--out out/porous_breakwater] [--set ...] [--no-run]

``--liu`` runs cases/porous_dam_break_liu.yaml (gauges every 2 cm) and compares the
free-surface profile at t = 0, 0.35, 0.75, 1.15, 1.55, 1.95 s with the laboratory profiles
(../shared/reference/liu1999_porous_dambreak_olaflow, b1..b6): RMS of the elevation
difference at the data points (at t = 0, whose data are the step's four corners, at the
gauges), and a plot. ``--bed`` runs cases/porous_bed.yaml and compares
the crest height H(x) / H_i, and with ``--control DIR`` (a run of cases/porous_bed_control.yaml,
the same wave over a solid floor, or of the bed itself with K_p / 100, ``--set
porous.zones.0.permeability=1.0246e-10 --set porous.zones.0.cf=1e-9``: the same particles and
interface with 1 % of the damping) the ratio H_bed / H_control gauge by gauge, which takes out
what the numerics alone do to the wave, with Packwood & Peregrine (1980) as the thesis reads it
(FORMULAS.md: H/H_i = 1/(1 + C_s H_i x / h0^2), C_s = 0.4 K_h h_p / (C_0 h0)) and with the same
energy balance over the bed's and the water's finite depths (ispher.porous.wave_damping), the wave's
energy from each gauge's record (c times the integral of eta^2 over the crest's passage, kinetic
= potential) against what that theory's dissipation, at the heights measured, leaves of it from
5 m on, and the pressure pairs 1 mm either side of the interface (difference over the local peak
dynamic pressure, goal under 5 %); with ``--series`` (repeated: a set of bed runs and their controls, one set
per D0 say) it plots each set's bed over control against distance in porous_bed_resolution.png and
prints its share of the theory's loss by slope (into --fig-dir; --out's own single-run figures then go into --out,
so that a --fig-dir of shipped figures keeps its porous_bed_attenuation.png). ``--darcy`` runs the falling column of tests/test_porous.py and prints the
measured speed against the Darcy-Forchheimer law. ``--breakwater`` runs
cases/submerged_breakwater.yaml and plots the free surface at WG1 and WG2 (no measured series
is in ../shared/reference: the plot is ispher's alone) and the pressure pair across the
breakwater's weather face, and the velocity fields at five instants 0.2 s apart centred on the
crest's arrival at the weather face (the thesis's 1.45 ... 2.25 s; its clock's origin is not
given) in breakwater_velocity.png; the same frames are in particles.xdmf for ParaView. K_p and C_f come from d50 and n by the
thesis's laws in every case: nothing is fitted to the data compared with.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))
from _refdata import load_run, overlays, particle_frames, pyplot, run_case, save_figure  # noqa: E402

LIU = ROOT.parent / "shared" / "reference" / "liu1999_porous_dambreak_olaflow"
LIU_TIMES = {"b1": 0.0, "b2": 0.35, "b3": 0.75, "b4": 1.15, "b5": 1.55, "b6": 1.95}
G = 9.81
# --bed: the distances over the bed (m) whose gauges the tables print (the last gauge is printed too); --at changes them
TABLE_DISTANCES = (0.5, 5.0, 10.0, 15.0, 17.0, 20.0, 25.0, 30.0, 33.0, 36.0)


def status_line(s: dict) -> str:
    """A run's status, size, steps, simulated end and wall time from its summary.json."""
    return (f"status {s.get('status')}, {s.get('n_fluid')} fluid particles, {s.get('n_steps')} steps to "
            f"{s.get('t_end')} s, {s.get('wall_time_s', float('nan')):.0f} s wall")


def gauge_profile(probes, t, prefix="G"):
    """(x, eta) of the gauges named ``{prefix}{x in mm}`` at the sample nearest ``t``."""
    k = int(np.argmin(np.abs(probes["t"] - t)))
    names = sorted((n for n in probes if n.startswith(prefix) and n[len(prefix):].isdigit()),
                   key=lambda n: int(n[len(prefix):]))
    x = np.array([int(n[len(prefix):]) / 1000.0 for n in names])
    return x, np.array([probes[n][k] for n in names]), float(probes["t"][k])


def liu(args):
    out = Path(args.out or "out/porous_liu")
    if not args.no_run:
        run_case(ROOT / "cases" / "porous_dam_break_liu.yaml", out, args.set)
    r = load_run(out)
    s = r["summary"]
    print(status_line(s))
    plt = pyplot()
    fig, axes = plt.subplots(len(LIU_TIMES), 1, figsize=(8, 13), sharex=True)
    print("\n| t (s) | RMS eta error (m) | RMS / reservoir depth 0.353 m | compared at |\n|---|---|---|---|")
    total = []
    for ax, (name, t) in zip(axes, LIU_TIMES.items()):
        data = np.loadtxt(LIU / f"{name}.dat")
        x, eta, t_run = gauge_profile(r["probes"], t)
        if name == "b1":
            # b1 (t = 0) is the initial step, four corner points: compared at the gauges instead (the gauges
            # within 2h of the reservoir's edge read the kernel's smoothing of the step)
            d = eta - np.interp(x, data[:, 0], data[:, 1])
            where = f"{len(x)} gauges"
        else:
            m = (data[:, 0] >= x[0]) & (data[:, 0] <= x[-1])
            d = np.interp(data[m, 0], x, eta) - data[m, 1]
            where = f"{int(m.sum())} data points"
        rms = float(np.sqrt(np.mean(d * d)))
        total.append(d)
        print(f"| {t:.2f} | {rms:.4f} | {rms / 0.35335:.1%} | {where} |")
        ax.plot(data[:, 0], data[:, 1], "ko", ms=3, label="Liu et al. 1999 (experiment)")
        ax.plot(x, eta, "-", label=f"ispher t = {t_run:.3f} s")
        ax.axvspan(0.30, 0.59, color="0.85", zorder=0)
        ax.set_ylabel("eta (m)")
        ax.set_ylim(0, 0.4)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"t = {t} s (RMS {rms * 100:.1f} cm)", fontsize=8)
    allv = np.concatenate(total)
    later = np.concatenate(total[1:])
    print(f"\nall six times: RMS {np.sqrt(np.mean(allv ** 2)):.4f} m; the five after the release: "
          f"{np.sqrt(np.mean(later ** 2)):.4f} m")
    axes[-1].set_xlabel("x (m); grey: porous block")
    fig.tight_layout()
    path = Path(args.fig_dir or out) / "liu1999_profiles.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def crest_passages(pr, x_bed):
    """``(distance over the bed, time of the crest, crest height, gauge name)`` of the gauges ``G<x>``
    the crest has passed: its maximum must come at least 0.5 s before the record ends (a gauge the
    wave has not reached reads only the still level)."""
    t = pr["t"]
    gauges = sorted((n for n in pr if n.startswith("G")), key=lambda n: float(n[1:]))
    rows = []
    late = t > 0.5
    for n in gauges:
        k = int(np.nanargmax(pr[n][late]))
        t_k, crest = t[late][k], float(pr[n][late][k])
        if t_k < t[-1] - 0.5 and crest > 0.2 * np.nanmax(pr[gauges[0]]):
            rows.append((float(n[1:]) - x_bed, float(t_k), crest, n))
    return rows


def crest_heights(pr, x_bed):
    """(distance over the bed, crest height) of the gauges the crest has passed (:func:`crest_passages`)."""
    return np.asarray([(d, c) for d, _, c, _ in crest_passages(pr, x_bed)])


def crests_by_distance(pr, x_bed, hi=1.0):
    """``{distance over the bed (rounded to 1e-6 m): crest height / hi}`` of the gauges the crest has passed
    (:func:`crest_heights`): the keys on which runs are matched gauge by gauge."""
    return {round(d, 6): c / hi for d, c in crest_heights(pr, x_bed)}


def level_ahead(t, eta, t_crest):
    """The still level a gauge reads 1.5-2 s before the crest passes it (m)."""
    return float(np.nanmean(eta[(t > t_crest - 2.0) & (t < t_crest - 1.5)]))


def record_energy(t, eta, t_crest, celerity, level, window=1.0):
    """``E / (rho g)`` (m^3) of the wave in a gauge's record: ``c int eta'^2 dt`` over ``t_crest +-
    window``, eta' measured from ``level``, the level the gauge read before the crest
    (:func:`level_ahead`: the still water's slow drift taken out). For a solitary wave kinetic = potential energy, so this is its whole
    energy; ``c int eta^2 dt`` is ``int eta^2 dx`` for a wave of fixed form passing at ``c``. The default
    window holds 99.9 % of a sech^2 wave with ``kappa c window >= 2.5`` (H/h0 = 0.275, h0 = 0.4 m:
    2.5). NaN when the record does not hold the whole window (a record cut by the run's end reads low)."""
    if t_crest - window < t[0] or t_crest + window > t[-1]:
        return np.nan
    w = (t > t_crest - window) & (t < t_crest + window)
    return float(celerity * np.trapezoid((eta[w] - level) ** 2, t[w]))


def energy_rows(pr, x_bed, *, h0, hp, kh, start=5.0):
    """The wave's energy gauge by gauge against what the bed's dissipation leaves of it: rows of
    ``(distance, H above the level ahead, E from the record, E of the solitary wave of H, E left)``,
    energies per ``rho g`` (m^3). "E left" is the finite-depth dissipation D(H) at the measured
    heights, integrated from the gauge nearest ``start`` m on and taken from the mean record energy
    of the gauges within 1 m of it (NaN before it). The crest's speed is fitted to the crest times
    of the nine gauges around each. A gauge whose record does not hold the crest's whole passage
    has the energy NaN (:func:`record_energy`)."""
    from ispher.porous.wave_damping import soliton_dissipation, soliton_energy

    rows = crest_passages(pr, x_bed)
    if len(rows) < 3:
        return []
    dist = np.array([r[0] for r in rows])
    t_c = np.array([r[1] for r in rows])
    speed = np.array([np.polyfit(t_c[max(0, i - 4):i + 5], dist[max(0, i - 4):i + 5], 1)[0]
                      for i in range(len(rows))])
    t = pr["t"]
    level = [level_ahead(t, pr[n], tk) for _, tk, _, n in rows]
    energy = np.array([record_energy(t, pr[n], tk, c, lv) for (_, tk, _, n), c, lv in zip(rows, speed, level)])
    crest = np.array([h - lv for (_, _, h, _), lv in zip(rows, level)])  # above the level ahead
    loss = np.array([soliton_dissipation(h, depth=h0, bed_depth=hp, conductivity=kh) for h in crest]) / speed
    first = int(np.argmin(np.abs(dist - start)))
    spent = np.concatenate([[0.0], np.cumsum(0.5 * (loss[1:] + loss[:-1]) * np.diff(dist))])
    near = np.abs(dist - dist[first]) <= 1.0 + 1e-9  # the start's energy from the gauges within 1 m (less noise)
    left = np.nanmean(energy[near]) - (spent - spent[first])
    left[:first] = np.nan
    return [(d, h, e, soliton_energy(h, h0), lft) for d, h, e, lft in zip(dist, crest, energy, left)]


def describe_control(folder) -> str:
    """What the ``--control`` run is, from its resolved case: the wave over a solid floor
    (cases/porous_bed_control.yaml) or over a bed that hardly lets water through (the shipped
    case with ``--set porous.zones.0.permeability=...``: the same particles and interface, a
    fraction of the damping)."""
    from ispher.case import load_case

    path = Path(folder) / "case.yaml"
    if not path.exists():
        return "control"
    case = load_case(path)
    if case.porous is None:
        return "solid-floor control"
    return f"control bed, K_p = {case.porous.zones[0].permeability:.3g} m2"


def print_energy(energy, control_energy, rho_g, control_name="control", at=TABLE_DISTANCES):
    """The table of :func:`energy_rows` in J/m (``rho_g`` = rho g) at the distances ``at`` and the last
    gauge, and the least-squares share of the dissipation the wave pays, also net of the control's own
    gain (``control_energy``: the control run's :func:`energy_rows`, ``control_name``
    (:func:`describe_control`), or empty)."""
    if not energy:
        return
    print("\n| distance over the bed (m) | wave energy from the gauge's record (J/m) | of a solitary wave of "
          "the crest's H | record / solitary | left by the finite-depth dissipation at the measured H | "
          "the wave's loss over that dissipation's |\n|---|---|---|---|---|---|")
    e0 = next(lft for *_, lft in energy if lft == lft)
    for d, h, e, es, lft in energy:
        if e != e:
            print(f"| {d:g} | (the record ends less than 1 s after the crest) | {rho_g * es:.1f} | | | |")
        elif d in at or d == energy[-1][0]:
            share = (e0 - e) / (e0 - lft) if lft == lft and e0 != lft else np.nan
            print(f"| {d:g} | {rho_g * e:.1f} | {rho_g * es:.1f} | {e / es:.3f} | {rho_g * lft:.1f} | {share:.2f} |")
    slopes = energy_slopes(energy)
    if slopes is None:
        return
    lo, hi, lost, taken = slopes
    print(f"\nFrom {lo:g} to {hi:g} m (least squares): the wave loses {rho_g * lost:.2f} J/m "
          f"per metre, the dissipation at its heights takes {rho_g * taken:.2f}: {lost / taken:.2f} of it.")
    control = energy_slopes(control_energy, hi) if control_energy else None
    if control is not None:
        gain = -control[2]
        print(f"Over {control[0]:g}-{control[1]:g} m the control's wave ({control_name}) gains {rho_g * gain:.2f} "
              f"J/m per metre; the bed's loss over the control's, {(lost + gain) / taken:.2f} of the dissipation.")


def energy_slopes(energy, upto=np.inf):
    """``(from, to, lost, taken)``: over the rows of :func:`energy_rows` from its start to ``upto`` m, the
    least-squares rate (per rho g, m^3 per metre) at which the record energy falls and at which the
    theory's dissipation takes it; None with fewer than three rows."""
    fit = np.array([(d, e, lft) for d, _, e, _, lft in energy if lft == lft and e == e and d <= upto + 1e-9])
    if len(fit) < 3:
        return None
    lost, taken = -np.polyfit(fit[:, 0], fit[:, 1], 1)[0], -np.polyfit(fit[:, 0], fit[:, 2], 1)[0]
    return fit[0, 0], fit[-1, 0], lost, taken


def mean_se(values):
    """Mean and standard error of the members' values (SE NaN for one member)."""
    v = np.asarray(values, float)
    return float(v.mean()), (float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else np.nan)


def slope_shares(bed_crests, control_crests, distances, *, hi, h0, hp, kh):
    """Each bed run's share of the finite-depth theory's loss by slope: the least-squares slope of
    ln(H_bed / mean H_control) against distance over ``distances`` (the gauges every run passed), over the
    same slope of ln(theory). One number per bed run from every gauge, so less noisy than the ratio at one
    gauge; ``bed_crests`` and ``control_crests`` are per run ``{distance: H / H_i}``."""
    from ispher.porous.wave_damping import solitary_attenuation

    d = np.asarray(distances, float)
    control = np.array([np.mean([c[x] for c in control_crests]) for x in distances])
    theory = np.polyfit(d, np.log(solitary_attenuation(d, hi=hi, h0=h0, hp=hp, conductivity=kh)), 1)[0]
    return [float(np.polyfit(d, np.log(np.array([b[x] for x in distances]) / control), 1)[0] / theory)
            for b in bed_crests]


def member_crests(bed_probes, control_probes, x_bed, hi, upto=np.inf):
    """Per run ``{distance: H / H_i}`` for the bed's and the control's runs, and the distances (up to ``upto`` m)
    whose gauges every run's crest passed."""
    bed_c = [crests_by_distance(pr, x_bed, hi) for pr in bed_probes]
    ctl_c = [crests_by_distance(pr, x_bed, hi) for pr in control_probes]
    common = sorted(d for d in set.intersection(*(set(c) for c in bed_c + ctl_c)) if d <= upto + 1e-9)
    return bed_c, ctl_c, common


def members_ratio(bed_crests, control_crests, d):
    """At distance ``d``: the bed's and the control's mean +- standard error, and the bed's mean over the
    control's with the two errors combined."""
    (mb, sb), (mc, sc) = mean_se([c[d] for c in bed_crests]), mean_se([c[d] for c in control_crests])
    ratio = mb / mc
    return (mb, sb), (mc, sc), (ratio, ratio * np.hypot(sb / mb, sc / mc))


def print_members(beds, controls, x_bed, *, hi, h0, hp, kh, rho_g, control_name, at=TABLE_DISTANCES, start=5.0,
                  upto=np.inf):
    """The bed's runs from several starts (``particles.jitter``) against the control's, as mean +- standard
    error over the members (a single run is one draw: at D0 = 0.02 m members differ by several per cent of
    H_i, docs/porous.md "Session 27"): crest heights at the distances ``at`` and the last common gauge up to
    ``upto`` m, the bed over the control with the errors combined and its share of the finite-depth
    theory's loss; that share by slope over every common gauge (:func:`slope_shares`); and the energy
    rates from ``start`` m on (:func:`energy_rows`)."""
    from ispher.porous.wave_damping import solitary_attenuation

    bed_pr, ctl_pr = [load_run(f)["probes"] for f in beds], [load_run(f)["probes"] for f in controls]
    bed_c, ctl_c, common = member_crests(bed_pr, ctl_pr, x_bed, hi, upto)
    print(f"\n### {len(beds)} bed run(s) against {len(controls)} {control_name} run(s): mean +- standard error\n\n"
          "| distance over the bed (m) | bed H/H_i | control H/H_i | bed / control | linear Darcy, finite depths "
          "| share of the theory's loss |\n|---|---|---|---|---|---|")
    for d in common:
        if d not in at and d != common[-1]:
            continue
        (mb, sb), (mc, sc), (ratio, se) = members_ratio(bed_c, ctl_c, d)
        theory = float(solitary_attenuation(d, hi=hi, h0=h0, hp=hp, conductivity=kh))
        print(f"| {d:g} | {mb:.3f} +- {sb:.3f} | {mc:.3f} +- {sc:.3f} | {ratio:.3f} +- {se:.3f} | {theory:.3f} | "
              f"{(1 - ratio) / (1 - theory):.2f} +- {se / (1 - theory):.2f} |")
    if len(common) >= 3:
        shares = slope_shares(bed_c, ctl_c, common, hi=hi, h0=h0, hp=hp, kh=kh)
        m, se = mean_se(shares)
        print(f"\nBy the least-squares slope of ln(bed / control) over {common[0]:g}-{common[-1]:g} m ({len(common)} "
              f"gauges), against the theory's: each bed over the controls' mean takes "
              f"{', '.join(f'{v:.2f}' for v in shares)} of the theory's loss; {m:.2f} +- {se:.2f}.")
    last = common[-1] if common else np.inf
    bed_e = [energy_slopes(energy_rows(pr, x_bed, h0=h0, hp=hp, kh=kh, start=start), last) for pr in bed_pr]
    ctl_e = [energy_slopes(energy_rows(pr, x_bed, h0=h0, hp=hp, kh=0.0, start=start), last) for pr in ctl_pr]
    if any(e is None for e in bed_e + ctl_e):
        return
    (ml, sl), (mg, sg) = mean_se([e[2] for e in bed_e]), mean_se([-e[2] for e in ctl_e])
    taken = float(np.mean([e[3] for e in bed_e]))
    print(f"\nEnergy from the records over {bed_e[0][0]:g}-{bed_e[0][1]:g} m (J/m per metre): the bed's wave loses "
          f"{rho_g * ml:.2f} +- {rho_g * sl:.2f} (members: {', '.join(f'{rho_g * e[2]:.2f}' for e in bed_e)}), "
          f"the control's gains {rho_g * mg:.2f} +- {rho_g * sg:.2f} (members: "
          f"{', '.join(f'{-rho_g * e[2]:.2f}' for e in ctl_e)}); the theory's dissipation takes {rho_g * taken:.2f}. "
          f"The bed's loss over the control's: {(ml + mg) / taken:.2f} +- {np.hypot(sl, sg) / taken:.2f} of it.")


def plot_theories(ax, distance, *, hi, h0, hp, kh):
    """H / H_i against ``distance`` over the bed by Packwood & Peregrine's formula and by the finite-depth
    theory, the two references of the bed's plots."""
    from ispher.porous.wave_damping import packwood_peregrine, solitary_attenuation

    ax.plot(distance, packwood_peregrine(distance, hi=hi, h0=h0, hp=hp, conductivity=kh), "k--",
            label="Packwood & Peregrine (1980), as the thesis reads it (thin bed, long wave)")
    ax.plot(distance, solitary_attenuation(distance, hi=hi, h0=h0, hp=hp, conductivity=kh), "k:",
            label="linear Darcy with the finite depths (docs/porous.md)")


def plot_series(series, x_bed, *, hi, h0, hp, kh, fig_dir):
    """``--series``: the bed over its control against distance, each series' members as mean +- standard error
    (:func:`members_ratio`), one series per D0 say, with the finite-depth theory and Packwood & Peregrine; written
    to fig_dir/porous_bed_resolution.png, and each series' share by slope (:func:`slope_shares`) printed and in
    its label. Returns ``{label: (distances, ratio, standard error, shares)}``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    read, far = {}, 0.0
    print("\n| series | bed runs | control runs | gauges (m) | share of the theory's loss by slope |\n|---|---|---|---|---|")
    for label, beds, controls in series:
        bed_c, ctl_c, common = member_crests([load_run(f)["probes"] for f in beds],
                                             [load_run(f)["probes"] for f in controls], x_bed, hi)
        if len(common) < 3:
            raise SystemExit(f"--series {label}: its runs share {len(common)} gauges over the bed; a slope needs 3")
        ratio, se = np.array([members_ratio(bed_c, ctl_c, d)[2] for d in common]).T
        shares = slope_shares(bed_c, ctl_c, common, hi=hi, h0=h0, hp=hp, kh=kh)
        m, sm = mean_se(shares)
        share = f"{m:.2f}" + (f" +- {sm:.2f}" if len(shares) > 1 else "")
        print(f"| {label} | {len(beds)} | {len(controls)} | {common[0]:g}-{common[-1]:g} | {share} "
              f"({', '.join(f'{v:.2f}' for v in shares)}) |")
        ax.errorbar(common, ratio, yerr=se, fmt="o-", ms=3, capsize=2,
                    label=f"{label}: {len(beds)} bed / {len(controls)} control runs, {share} of the theory's loss")
        read[label] = (np.array(common), ratio, se, shares)
        far = max(far, common[-1])
    plot_theories(ax, np.linspace(0.0, far, 100), hi=hi, h0=h0, hp=hp, kh=kh)
    ax.set_ylabel("H_bed / H_control (mean +- standard error)")
    save_figure(fig, ax, fig_dir, "porous_bed_resolution.png",
                title="porous bed over its control, by resolution (share: least-squares slope of "
                      "ln(bed / control) over the theory's)",
                xlabel="distance travelled over the porous bed (m)")
    return read


def bed(args):
    from ispher.case import load_case
    from ispher.porous.properties import hydraulic_conductivity
    from ispher.porous.wave_damping import packwood_peregrine, solitary_attenuation

    out = Path(args.out or "out/porous_bed")
    case_path = ROOT / "cases" / "porous_bed.yaml"
    if not args.no_run:
        run_case(case_path, out, args.set)
    # the run's own resolved case (its zone's K_p, its D0), or the shipped one with --set if it has none
    case = load_case(out / "case.yaml") if (out / "case.yaml").exists() else load_case(case_path, args.set)
    zone = case.porous.zones[0]
    x_bed = min(p[0] for p in zone.polygon)
    h_p = max(p[1] for p in zone.polygon)
    h0 = 0.8 - h_p
    hi = case.waves.paddle.goring.amplitude
    kh = hydraulic_conductivity(zone.permeability, case.fluid.viscosity, G)
    runs = [(out, "ispher")] + overlays(args.also)
    control, control_energy, control_name = {}, [], ""
    if args.control:  # the same wave over a solid floor or a bed that hardly lets water through, gauge by gauge
        c_probes = load_run(args.control[0])["probes"]
        names = sorted({describe_control(c) for c in args.control})
        control_name = names[0] if len(names) == 1 else "controls: " + "; ".join(names)
        control = crests_by_distance(c_probes, x_bed)
        control_energy = energy_rows(c_probes, x_bed, h0=h0, hp=h_p, kh=0.0, start=args.energy_from)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    pair_plot = None  # the first run's pairs against time (thesis fig. 6.4)
    for folder, label in runs:
        r = load_run(folder)
        s, pr = r["summary"], r["probes"]
        print(f"\n## {label} ({folder}): {status_line(s)}")
        rows = crest_heights(pr, x_bed)
        if not len(rows):
            continue
        dist, crest = rows[:, 0], rows[:, 1]
        theory = packwood_peregrine(dist, hi=hi, h0=h0, hp=h_p, conductivity=kh)
        finite = solitary_attenuation(dist, hi=hi, h0=h0, hp=h_p, conductivity=kh)
        print(f"H_i = {hi} m (paddle target); crest at the first gauge (x = {dist[0] + x_bed:g} m): {crest[0]:.4f} m")
        ratio = np.array([c / control.get(round(d, 6), np.nan) for d, c in zip(dist, crest)])
        print(f"\n| distance over the bed (m) | H/H_i | H/H(first gauge) | H / H({control_name or 'control'}) | "
              "Packwood & Peregrine | linear Darcy, finite depths |\n|---|---|---|---|---|---|")
        for d, c, q, th, fd in zip(dist, crest, ratio, theory, finite):
            if d in args.at or d == dist[-1]:
                print(f"| {d:g} | {c / hi:.3f} | {c / crest[0]:.3f} | {q:.3f} | {th:.3f} | {fd:.3f} |")
        print_energy(energy_rows(pr, x_bed, h0=h0, hp=h_p, kh=kh, start=args.energy_from), control_energy,
                     case.fluid.density * G, control_name, args.at)
        ax.plot(dist, crest / hi, "o-", ms=3, label=f"{label}: H/H_i")
        if control:
            ax.plot(dist, ratio, "s-", ms=3, label=f"{label}: H / H({control_name})")
        pairs = [x for x in (10, 15, 20) if f"P{x}_above" in pr]
        if pairs:
            print("\n| x (m) | peak dynamic pressure above / below (Pa) | peak difference / peak | largest "
                  "instantaneous difference / peak |\n|---|---|---|---|")
        late = pr["t"] > 0.05  # the first sample precedes the first solve
        for x in pairs:
            # dynamic pressure: minus the still-water hydrostatic pressure at each probe (y = 0.401, 0.399 m)
            a = pr[f"P{x}_above"][late] - 1000.0 * G * (0.8 - 0.401)
            b = pr[f"P{x}_below"][late] - 1000.0 * G * (0.8 - 0.399)
            peak = max(np.nanmax(a), np.nanmax(b))
            print(f"| {x} | {np.nanmax(a):.0f} / {np.nanmax(b):.0f} | {abs(np.nanmax(a) - np.nanmax(b)) / peak:.1%} | "
                  f"{np.nanmax(np.abs(a - b)) / peak:.1%} |")
            if folder != runs[0][0]:
                continue
            if pair_plot is None:
                pair_plot = plt.subplots(len(pairs), 1, figsize=(8, 2.6 * len(pairs)), squeeze=False)
            pax = pair_plot[1][pairs.index(x), 0]
            t = pr["t"][late]
            pax.plot(t, a, lw=0.8, label=f"x = {x} m, y = +1 mm (clear water)")
            pax.plot(t, b, lw=0.8, label=f"x = {x} m, y = -1 mm (bed)")
            pax.plot(t, a - b, lw=0.8, color="k", label="above - below")
            pax.set_ylabel("dynamic P (Pa)")
    if args.control and (args.member or len(args.control) > 1):
        print_members([out] + args.member, args.control, x_bed, hi=hi, h0=h0, hp=h_p, kh=kh,
                      rho_g=case.fluid.density * G, control_name=control_name, at=args.at,
                      start=args.energy_from, upto=args.upto)
    # with --series, --fig-dir is the resolution figure's; --out's single-run figures stay in --out
    single_dir = out if args.series else (args.fig_dir or out)
    if args.series:
        plot_series(args.series, x_bed, hi=hi, h0=h0, hp=h_p, kh=kh, fig_dir=args.fig_dir or out)
    if pair_plot is not None:
        save_figure(pair_plot[0], pair_plot[1][:, 0], single_dir, "porous_bed_pressure_pairs.png",
                    title=f"pressure pairs 1 mm either side of the interface ({runs[0][1]}, "
                    f"D0 = {case.particles.spacing:g} m)", xlabel="t (s)")
    print("\n(Packwood & Peregrine at 36 m: 0.694 by the formula, its thin-bed long-wave limit; with the "
          f"bed's and the water's finite depths (ispher.porous.wave_damping): "
          f"{solitary_attenuation(36.0, hi=hi, h0=h0, hp=h_p, conductivity=kh):.3f}; the thesis SPH: 0.672)")
    plot_theories(ax, np.linspace(0, 38.0, 200), hi=hi, h0=h0, hp=h_p, kh=kh)
    ax.plot([36.0], [0.672], "r^", label="thesis SPH at 36 m")
    ax.set_ylabel("H / H_i")
    if control:
        cd = np.array(sorted(control))
        ax.plot(cd, np.array([control[d] for d in cd]) / hi, "x:", ms=3, color="grey",
                label=f"{control_name}: H/H_i")
    ax.set_ylim(0, 1.25)
    save_figure(fig, ax, single_dir, "porous_bed_attenuation.png",
                title="solitary wave over a porous bed: crest height against distance",
                xlabel="distance travelled over the porous bed (m)")


def breakwater(args):
    out = Path(args.out or "out/porous_breakwater")
    if not args.no_run:
        run_case(ROOT / "cases" / "submerged_breakwater.yaml", out, args.set)
    from ispher.case import load_case

    r = load_run(out)
    s, pr = r["summary"], r["probes"]
    print(status_line(s))
    case = load_case(out / "case.yaml")  # the run's own geometry: the breakwater and the gauges
    block = np.asarray(case.porous.zones[0].polygon, float)
    gauge_x = {p.name: p.x for p in case.probes if p.type == "gauge"}
    t = pr["t"]
    t_crest = {}
    for g in ("WG1", "WG2"):
        k = int(np.nanargmax(pr[g]))
        t_crest[g] = t[k]
        print(f"{g}: crest {pr[g][k]:.4f} m at {t[k]:.3f} s, trough after it {np.nanmin(pr[g][k:]):.4f} m")
    x_face = block[:, 0].min()  # the weather face
    t_face = t_crest["WG1"] + (t_crest["WG2"] - t_crest["WG1"]) * (x_face - gauge_x["WG1"]) / (
        gauge_x["WG2"] - gauge_x["WG1"])  # the crest's arrival at the weather face, between the gauges
    late = t > 0.05  # the first sample precedes the first solve
    a, b = pr["P_front"][late], pr["P_front_in"][late]
    dyn = np.nanmax(np.abs(0.5 * (a + b) - 1000.0 * G * (0.106 - 0.03)))
    print(f"pressure pair across the weather face: max |difference| {np.nanmax(np.abs(a - b)):.0f} Pa, "
          f"{np.nanmax(np.abs(a - b)) / dyn:.1%} of the peak dynamic pressure {dyn:.0f} Pa")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    d0 = case.particles.spacing
    for g in ("WG1", "WG2"):
        ax.plot(t, pr[g], label=f"{g}, D0 = {d0:g} m")
    for folder, label in overlays(args.also):
        other = load_run(folder)["probes"]
        for g, style in (("WG1", ":"), ("WG2", "--")):
            k = int(np.nanargmax(other[g]))
            print(f"{label}: {g} crest {other[g][k]:.4f} m at {other['t'][k]:.3f} s")
            ax.plot(other["t"], other[g], style, lw=1.0, label=f"{g}, {label}")
    ax.set_ylabel("eta (m)")
    save_figure(fig, ax, args.fig_dir or out, "breakwater_gauges.png",
                title="submerged porous breakwater: free surface 1.8 m before (WG1) and after (WG2) it",
                xlabel="t (s), from the paddle's start")
    if t[-1] >= t_face + FIELD_OFFSETS[-1]:
        velocity_fields(out, Path(args.fig_dir or out), t_face, block)


# the thesis's velocity fields are at t = 1.45, 1.65, 1.85, 2.05, 2.25 s (CASES.md §7) on a clock
# whose origin it does not give; here: the same five instants 0.2 s apart, centred on the crest's
# arrival at the weather face (an assumption, stated on the figure)
FIELD_OFFSETS = (-0.4, -0.2, 0.0, 0.2, 0.4)


def velocity_fields(out: Path, fig_dir: Path, t_face: float, block: np.ndarray):
    """Speed of the fluid particles around the breakwater (outline ``block``) at ``t_face`` +
    FIELD_OFFSETS (thesis 6.6's figures; ``t_face`` the crest's arrival at the weather face),
    from 0.3 m before the block to 0.32 m after it; the same fields are in particles.xdmf for
    ParaView."""
    plt = pyplot()
    x0, x1, y0, y1 = block[:, 0].min() - 0.3, block[:, 0].max() + 0.32, 0.0, 0.17
    times = [t_face + dt for dt in FIELD_OFFSETS]
    fig, axes = plt.subplots(len(times), 1, figsize=(8, 1.6 * len(times)), sharex=True)
    for ax, fr in zip(axes, particle_frames(out, times)):
        t, x, u, kind = fr["t"], fr["x"], fr["u"], fr["kind"]
        sel = (kind == 0) & (x[:, 0] > x0) & (x[:, 0] < x1) & (x[:, 1] > y0) & (x[:, 1] < y1)
        speed = np.hypot(u[sel, 0], u[sel, 1])
        sc = ax.scatter(x[sel, 0], x[sel, 1], c=speed, s=2, cmap="viridis", vmin=0.0, vmax=0.5)
        q = sel & (np.arange(len(x)) % 7 == 0)
        ax.quiver(x[q, 0], x[q, 1], u[q, 0], u[q, 1], scale=6.0, width=0.002)
        ax.add_patch(plt.Polygon(block, closed=True, fill=False, ec="r", lw=1.0, label="breakwater"))
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_ylabel(f"t = {t:.2f} s\ny (m)", fontsize=7)
    fig.colorbar(sc, ax=list(axes), label="speed (m/s)", shrink=0.6)
    axes[0].set_title(f"submerged porous breakwater: velocity, crest at the weather face at t = {t_face:.2f} s "
                      "(thesis: 1.45 ... 2.25 s, origin not given)\narrows: every 7th particle", fontsize=8)
    axes[-1].set_xlabel("x (m)")
    fig_dir.mkdir(parents=True, exist_ok=True)
    path = fig_dir / "breakwater_velocity.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def darcy(args):
    sys.path.insert(0, str(ROOT / "tests"))
    from test_porous import column_speeds, darcy_column
    from ispher.case import case_from_dict

    for d0 in (0.01, 0.005):
        rows = column_speeds(case_from_dict(darcy_column(d0=d0), source="<column>", overrides=args.set))
        late = rows[rows[:, 0] > 0.05]
        ratio = late[:, 1] / late[:, 2]
        print(f"D0 = {d0} m: {len(rows)} steps; measured / Darcy-Forchheimer speed over t > 0.05 s: "
              f"{ratio.min():.4f} ... {ratio.max():.4f} (mean {ratio.mean():.4f}); speed {late[-1, 1]:.4f} m/s")


def distances(text: str) -> tuple:
    """``--at``'s comma list of distances (m)."""
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected distances in metres, a comma list such as 1,2.5,5")


def series_option(text: str) -> tuple:
    """``--series``' ``LABEL=BED[,BED...]:CONTROL[,CONTROL...]`` (run folders; the label may hold '=', the folders
    may not)."""
    label, _, runs = text.rpartition("=")
    beds, _, controls = runs.partition(":")
    if not (label and beds and controls):
        raise argparse.ArgumentTypeError(f"{text!r}: expected LABEL=BED[,BED...]:CONTROL[,CONTROL...], such as "
                                         "'D0 = 0.01 m=out/bed,out/bed_j1:out/ctl,out/ctl_j1'")
    return label, [Path(b) for b in beds.split(",")], [Path(c) for c in controls.split(",")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--liu", action="store_true")
    what.add_argument("--bed", action="store_true")
    what.add_argument("--darcy", action="store_true")
    what.add_argument("--breakwater", action="store_true")
    ap.add_argument("--out", default=None)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--no-run", action="store_true")
    ap.add_argument("--fig-dir", default=None)
    ap.add_argument("--control", action="append", default=[],
                    help="--bed: the run folder of cases/porous_bed_control.yaml (solid floor), or of the bed "
                         "with a low permeability (--set porous.zones.0.permeability=...); its crest heights "
                         "divide the bed's, gauge by gauge. Repeat it for runs from other starts "
                         "(particles.jitter_seed): the first divides the single-run tables, all enter the mean")
    ap.add_argument("--member", action="append", default=[],
                    help="--bed: another run of the bed from another start (particles.jitter_seed); with --control, "
                         "the bed's and the control's runs are compared as mean +- standard error")
    ap.add_argument("--also", action="append", default=[],
                    help="--bed, --breakwater: another run folder to overlay, DIR or DIR=LABEL (e.g. averaging "
                         "none, or another D0)")
    ap.add_argument("--at", type=distances, default=TABLE_DISTANCES,
                    help="--bed: the distances over the bed (m) the tables print, a comma list (default "
                         f"{','.join(f'{d:g}' for d in TABLE_DISTANCES)}; the last gauge is always printed)")
    ap.add_argument("--energy-from", type=float, default=5.0,
                    help="--bed: the distance over the bed (m) from which the energy the theory's dissipation "
                         "leaves, and the energy rates, are counted (default 5: over the first metres past the step the "
                         "wave is still taking its form and its records' energy rises, docs/porous.md \"Session 28\")")
    ap.add_argument("--upto", type=float, default=np.inf,
                    help="--bed with --member or several --control: compare the runs over the first UPTO metres of "
                         "the bed only (to match a shorter tank's range)")
    ap.add_argument("--series", type=series_option, action="append", default=[],
                    help="--bed: LABEL=BED[,BED...]:CONTROL[,CONTROL...], a set of bed runs and their controls (one D0, "
                         "several starts); repeat it for each set. Plots the bed over the control against distance, "
                         "set by set, in porous_bed_resolution.png, and prints each set's share of the theory's loss "
                         "by slope")
    args = ap.parse_args()
    (liu if args.liu else bed if args.bed else breakwater if args.breakwater else darcy)(args)


if __name__ == "__main__":
    main()
