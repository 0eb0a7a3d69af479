"""tools/validate_porous.py's energy measure of the porous bed, on a wave whose energy is known.

A solitary wave eta = H sech^2(kappa (x - c t)) whose height falls over the bed exactly as the
finite-depth Darcy theory says (ispher.porous.wave_damping.solitary_attenuation), read at gauges
1 m apart on a still level offset by 0.5 mm: each gauge's record must give the solitary wave's
energy of its height, and the energy the theory's dissipation leaves at the measured heights must
be the record's. So a run whose wave loses only part of what its bed dissipates (docs/porous.md,
"Session 26") shows it, and a wave that follows the theory reads 1."""
import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))


H0 = HP = 0.4
HI, X_BED = 0.11, 3.0


def decaying_wave_records(t_end=16.0, kh_scale=1.0):
    """Gauge records (every metre from x = 4 m) of a solitary wave that loses height over the bed as the
    finite-depth theory says (for ``kh_scale`` times the bed's conductivity: 0 holds H_i), on a level
    0.5 mm up; and the bed's Darcy conductivity."""
    from ispher.porous.properties import hydraulic_conductivity, mcdougal_permeability
    from ispher.porous.wave_damping import soliton_celerity, solitary_attenuation
    from ispher.waves.solitary import elevation

    kh = hydraulic_conductivity(mcdougal_permeability(0.0055, 0.39), 1e-6, 9.81)
    c = soliton_celerity(HI, H0)
    gauges = np.arange(4.0, 31.0)
    t = np.arange(0.0, t_end, 0.002)
    front = X_BED + 1.0 - c * 3.0 + c * t  # the crest reaches the first gauge at 3 s
    pr = {"t": t}
    heights = (solitary_attenuation(gauges - X_BED, hi=HI, h0=H0, hp=HP, conductivity=kh * kh_scale) if kh_scale
               else np.ones(len(gauges)))
    for x, ratio in zip(gauges, heights):
        pr[f"G{x:g}"] = 0.0005 + elevation(x - front, amplitude=HI * ratio, depth=H0, crest_x=0.0)
    return pr, gauges, kh


def test_the_energy_records_of_a_wave_that_follows_the_theory_balance_its_dissipation():
    from validate_porous import energy_rows

    pr, gauges, kh = decaying_wave_records()
    rows = energy_rows(pr, X_BED, h0=H0, hp=HP, kh=kh)
    assert len(rows) == len(gauges)  # every crest passes a gauge before the record ends
    checked = 0
    for dist, height, energy, solitary, left in rows:
        assert energy == pytest.approx(solitary, rel=5e-3)  # the record's energy is the solitary wave's (0.26 %)
        if left == left and dist > 5.0:
            assert energy == pytest.approx(left, rel=5e-3), dist  # the theory's dissipation accounts for its loss (0.21 %)
            checked += 1
    assert checked >= 20
    assert rows[-1][2] < 0.8 * rows[0][2]  # the wave did lose energy (23 % by 27 m)


def test_a_gauge_whose_record_ends_before_the_crest_has_passed_has_no_energy():
    """A record cut 0.7 s after the last crest (a run's end) would miss the wave's tail and read its
    energy low; energy_rows gives NaN there and the others as before."""
    from validate_porous import crest_passages, energy_rows, energy_slopes

    full, _, kh = decaying_wave_records()
    rows = energy_rows(full, X_BED, h0=H0, hp=HP, kh=kh)
    t_last = float(np.max([tc for _, tc, _, _ in crest_passages(full, X_BED)]))  # the crest at x = 30 m
    cut, _, _ = decaying_wave_records(t_end=t_last + 0.7)
    short = energy_rows(cut, X_BED, h0=H0, hp=HP, kh=kh)
    assert len(short) == len(rows)  # the crest itself is still read at the last gauge
    assert short[-1][2] != short[-1][2]  # NaN: its window (crest +- 1 s) runs past the record
    for (d, _, e, _, _), (d2, _, e2, _, _) in zip(rows[:-2], short[:-2]):
        assert d == d2 and e2 == pytest.approx(e, rel=1e-9)
    lo, hi, lost, taken = energy_slopes(short)
    assert hi < rows[-1][0] and lost == pytest.approx(taken, rel=0.05)  # the cut gauge left out of the rate


def _write_probes(folder, pr):
    folder.mkdir(parents=True)
    names = list(pr)
    np.savetxt(folder / "probes.csv", np.column_stack([pr[n] for n in names]), delimiter=",",
               header=",".join(names), comments="")
    (folder / "diagnostics.csv").write_text("t,dt\n0,0.001\n")  # what load_run also reads
    return folder


def _members(tmp_path):
    """Two bed runs that follow the theory (scaled by 0.99 and 1.01) and two controls that hold H_i (0.995,
    1.005), as run folders; and the bed's conductivity."""
    pr, _, kh = decaying_wave_records()
    beds, controls = [], []
    for k, scale in enumerate((0.99, 1.01)):
        beds.append(_write_probes(tmp_path / f"bed{k}", {n: (v if n == "t" else scale * v) for n, v in pr.items()}))
    flat, _, _ = decaying_wave_records(kh_scale=0.0)
    for k, scale in enumerate((0.995, 1.005)):
        controls.append(_write_probes(tmp_path / f"ctl{k}", {n: (v if n == "t" else scale * v) for n, v in flat.items()}))
    return beds, controls, kh


def test_members_of_a_bed_that_follows_the_theory_over_a_control_that_holds_read_the_theorys_loss(tmp_path, capsys):
    """``--member`` / repeated ``--control``: bed runs whose heights follow the finite-depth theory
    (scaled by 0.99 and 1.01: two draws) over controls that hold H_i (0.995 and 1.005) read the
    theory's loss, share 1, within the members' spread, and the energy rates likewise."""
    from validate_porous import print_members

    beds, controls, kh = _members(tmp_path)
    print_members(beds, controls, X_BED, hi=HI, h0=H0, hp=HP, kh=kh, rho_g=1000.0 * 9.81, control_name="control")
    out = capsys.readouterr().out
    rows = [line.split("|") for line in out.splitlines() if line.startswith("| 20 |")]
    assert rows, out
    bed, ctl, ratio, theory, share = (cell.strip() for cell in rows[0][2:7])
    # the members' mean follows the theory; crest heights are read from the gauges' datum, so the
    # records' level 0.5 mm up adds 0.5 / 110 = 0.45 % of H_i to both
    assert float(bed.split()[0]) == pytest.approx(float(theory) + 0.0045, abs=2e-3)
    assert float(ctl.split()[0]) == pytest.approx(1.0045, abs=2e-3)
    value, se = float(share.split()[0]), float(share.split()[-1])
    assert value == pytest.approx(1.0, abs=0.02) and 0.0 < se < 0.2  # a 1 % spread is a few per cent of the loss
    assert "of it" in out and float(out.split("The bed's loss over the control's: ")[1].split()[0]) == pytest.approx(1.0, abs=0.05)


def test_the_members_table_prints_the_distances_asked_for_and_counts_energy_from_the_start_given(tmp_path, capsys):
    """``--at`` and ``--energy-from`` (a short bed): the table has the rows asked for and the last common
    gauge, no others; the energy rates start at the distance given and still read the theory's loss."""
    from validate_porous import print_members

    beds, controls, kh = _members(tmp_path)
    print_members(beds, controls, X_BED, hi=HI, h0=H0, hp=HP, kh=kh, rho_g=1000.0 * 9.81, control_name="control",
                  at=(2.0, 7.0), start=2.0)
    out = capsys.readouterr().out
    rows = [line.split("|")[1].strip() for line in out.splitlines() if line.startswith("| ") and "---" not in line]
    assert rows[1:] == ["2", "7", "27"], out  # after the header; the last gauge the crest passed is x = 30 m
    assert "over 2-27 m" in out
    assert float(out.split("The bed's loss over the control's: ")[1].split()[0]) == pytest.approx(1.0, abs=0.05)


def test_the_share_by_slope_reads_one_for_beds_that_follow_the_theory_and_a_half_for_half_its_conductivity():
    """slope_shares: beds that follow the finite-depth theory at any constant scale (0.99, 1.01: a draw's
    offset does not enter a slope) read 1; a bed with half the conductivity reads about a half (the loss is
    nearly linear in K_h at these heights)."""
    from validate_porous import crests_by_distance, slope_shares

    def crests(pr, scale=1.0):
        return {d: scale * c for d, c in crests_by_distance(pr, X_BED, HI).items()}

    pr, _, kh = decaying_wave_records()
    half, _, _ = decaying_wave_records(kh_scale=0.5)
    flat, _, _ = decaying_wave_records(kh_scale=0.0)
    beds = [crests(pr, 0.99), crests(pr, 1.01), crests(half)]
    controls = [crests(flat, 0.995), crests(flat, 1.005)]
    common = sorted(set.intersection(*(set(c) for c in beds + controls)))
    shares = slope_shares(beds, controls, common, hi=HI, h0=H0, hp=HP, kh=kh)
    # 0.995: crest heights are read from the gauges' datum, and the records' level 0.5 mm up flattens them
    assert shares[0] == pytest.approx(1.0, abs=0.01) and shares[1] == pytest.approx(shares[0], abs=1e-9)
    assert shares[2] == pytest.approx(0.5, abs=0.03)  # 0.512


def test_the_resolution_plot_reads_each_set_of_runs_against_its_own_controls(tmp_path, capsys):
    """``--series``: two sets of runs, each over its own controls: beds that follow the theory (0.99, 1.01) and
    a bed with half the conductivity; each set's mean ratio and share by slope are its own (1 and about a half),
    the figure is written, and a malformed option names what is expected."""
    import argparse

    from ispher.porous.wave_damping import solitary_attenuation
    from validate_porous import plot_series, series_option

    beds, controls, kh = _members(tmp_path)
    half, _, _ = decaying_wave_records(kh_scale=0.5)
    half_bed = _write_probes(tmp_path / "half", half)
    label = "D0 = 0.01 m"
    full = series_option(f"{label}={beds[0]},{beds[1]}:{controls[0]},{controls[1]}")
    assert full == (label, beds, controls)  # the label may hold '='
    read = plot_series([full, ("half K_h", [half_bed], controls[:1])], X_BED, hi=HI, h0=H0, hp=HP, kh=kh,
                       fig_dir=tmp_path / "fig")
    assert (tmp_path / "fig" / "porous_bed_resolution.png").stat().st_size > 10_000
    d, ratio, se, shares = read[label]
    theory = solitary_attenuation(d, hi=HI, h0=H0, hp=HP, conductivity=kh)
    # the records' level 0.5 mm up adds 0.45 % of H_i to both crests, so the ratio sits a little above the theory
    assert np.all(np.abs(ratio - theory) < 2.5e-3 + 0.0045 * (1 - theory)), (d, ratio - theory)
    # members 0.99 and 1.01 (standard error 1 %) over controls 0.995 and 1.005 (0.5 %)
    assert se == pytest.approx(ratio * np.hypot(0.01, 0.005), rel=1e-6)
    assert np.mean(shares) == pytest.approx(1.0, abs=0.01)
    assert read["half K_h"][3][0] == pytest.approx(0.5, abs=0.03)
    out = capsys.readouterr().out
    assert f"| {label} | 2 | 2 | 1-27 |" in out and "| half K_h | 1 | 1 |" in out
    with pytest.raises(argparse.ArgumentTypeError, match="LABEL=BED"):
        series_option("out/bed,out/ctl")
