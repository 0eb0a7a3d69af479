# Dam break of Lee et al. (2011), thesis 5.2 (CASES.md §2): the alpha study of the mixed source term.
# Thesis: 1.6 m x 1.6 m tank, 0.4 m x 0.8 m column, D0 = 0.01 m (3200 fluid particles), 3 s,
# probe P on the right wall 0.02 m above the bottom, alpha ~ 0.03 (from H/L = 0.8 / 1.2 = 0.67).
# Reported: impact peak before 0.5 s (front at the wall ~0.44 s, run-up maximum ~0.6 s),
# plunging ~1.3 s, return bore ~2.8 s; E_den: alpha = 1 under 1 %, alpha = 0 up to ~24 %,
# mixed 2-3 % above alpha = 1 (thesis 5.5.1). Compared by tools/compare_alpha_lee2011.py.
name: dam_break_lee2011
description: Lee et al. (2011) dam break, thesis 5.2 (mixed source term, alpha = 0.03)
particles:
  spacing: 0.01            # thesis 5.2: D0 = 0.01 m, as Lee et al. (40 x 80 = 3200 fluid particles)
  smoothing_ratio: 1.3     # h = 1.3 D0, the ispher default (the thesis does not state h)
geometry:
  # thesis 5.2: the tank is 1.6 m x 1.6 m (walls left, right, bottom; open top as in Lee et al.'s sketch)
  tank: {length: 1.6, height: 1.6}
  fluid_blocks:
    # thesis 5.2: the column is 0.4 m wide and 0.8 m high against the left wall
    - {name: column, origin: [0.0, 0.0], size: [0.4, 0.8]}
ppe:
  # thesis 5.2: "evaluated to be around 0.03" from H/L (Gui et al. 2014); alpha: auto with
  # alpha_auto: {height: 0.8, length: 1.2} gives 0.0257 from the H/L fit (ispher/case/alpha_fit.py)
  alpha: 0.03
time:
  end: 3.0                 # thesis 5.2: "carried out up to 3 s" (three pressure peaks, the last ~2.8 s)
  cfl: 0.1                 # thesis 3.17: C = 0.1
output:
  interval: 0.02           # CHOSEN: 150 snapshots over 3 s (the thesis shows 0.3, 0.44, 0.6, 1.2, 1.34 s)
probes:
  # thesis 5.2: P on the right wall (x = 1.6 m) 0.02 m above the bottom, pressure interpolated
  # from the wall particles adjacent to P (radius 0: the two nearest, as the thesis does)
  - name: P
    position: [1.6, 0.02]
