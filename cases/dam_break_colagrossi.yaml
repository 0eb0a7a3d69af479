# Dam break of Colagrossi & Landrini (2003), thesis 5.4 (CASES.md §3): pressure on the right wall
# against Buchner's (2002) experiment, with Marrone et al.'s (2011) delta-SPH as a peer.
# Thesis: column 2 m wide x H = 1 m high, right wall 5.366 m from the left wall, D0 = 0.02 m,
# mixed source term (eq. 5.1). Time is compared as t sqrt(g/H), pressure as p / (rho g H);
# largest peak near t sqrt(g/H) = 6 (the plunging jet). Compared by tools/compare_colagrossi.py.
name: dam_break_colagrossi
description: Colagrossi & Landrini (2003) dam break, thesis 5.4 (mixed source term), vs Buchner (2002) P1
particles:
  spacing: 0.02            # thesis 5.4: D0 = 0.02 m (H/D0 = 50; 100 x 50 = 5000 fluid particles)
  smoothing_ratio: 1.3     # h = 1.3 D0, the ispher default (the thesis does not state h)
geometry:
  # thesis 5.4: the right wall is 5.366 m (5.366 H) from the left wall.
  # CHOSEN: height 3 m = 3 H; the thesis gives none. The jet on the right wall rises to about
  # 2 H in Colagrossi & Landrini's snapshots; other codes use 2.5 H to 4 H (an open top here).
  tank: {length: 5.366, height: 3.0}
  fluid_blocks:
    # thesis 5.4: the column is 2 m wide (2 H) and H = 1 m high against the left wall
    - {name: column, origin: [0.0, 0.0], size: [2.0, 1.0]}
ppe:
  # CHOSEN: the thesis does not state alpha for this scene. alpha: auto takes it from H/L by
  # the thesis 4.6 fit with H = 1 m (column height) and L = 3.366 m (the run from the column to
  # the right wall, 5.366 - 2): H/L = 0.297, alpha = 0.0459 (recorded in the resolved case).
  alpha: auto
  alpha_auto: {height: 1.0, length: 3.366}
time:
  # CHOSEN: Buchner's P1 record ends at t sqrt(g/H) = 7.30 (t = 2.33 s at H = 1 m); 2.4 s covers it.
  end: 2.4
  cfl: 0.1                 # thesis 3.17: C = 0.1
output:
  interval: 0.02           # CHOSEN: 120 snapshots
probes:
  # Buchner's sensor P1: centre 0.267 H above the floor on the right wall (160 mm at H = 600 mm,
  # ../shared/reference/trixi_dambreak_2d/README.md); radius 0: the two nearest wall particles,
  # as the thesis reads wall pressure. Reference: Buchner P1 converted to SI at H = 1 m by
  # tools/convert_buchner.py (Froude scaling, stated in the CSV's header).
  - name: P1
    position: [5.366, 0.267]
    reference: {csv: reference/buchner2002_P1_H1m.csv, label: Buchner (2002) P1}
  # ALSO ADDED: 0.2 H, where PySPH and many SPH codes probe for Buchner's P1 (Adami et al. 2012 note
  # that the numerical probe is often shifted from the experiment's). Reported beside P1, not tuned.
  - name: P1_02H
    position: [5.366, 0.2]
