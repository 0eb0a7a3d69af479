# Solitary wave on a flat bed (verification, issue 4; thesis 3.23-3.26, CASES.md "verification").
# d = 0.15 m, A = 0.03 m (A/d = 0.2), D0 = 0.01 m (15 particles over the depth, A = 3 D0 so
# that the stacked crest column holds exactly A).
# Chosen here (not from the thesis): the scale (d = 0.15 m, a laboratory flume), the crest
# 7 d from the left wall (eta there is 1.8 % of A), 10 d of travel between the gauges G0
# and G10, and a right end with an absorbing zone 8 d long (a solitary wave of A/d = 0.2
# is about 15 d long between its 1 % points). Gauges read eta = surface elevation - d.
name: solitary_flat
description: Solitary wave A/d = 0.2 crossing a flat channel over 10 depths into an absorbing zone.
particles:
  spacing: 0.01
geometry:
  tank: {length: 4.2, height: 0.3}          # 28 d
  fluid_blocks:
    - {name: still_water, origin: [0.0, 0.0], size: [4.2, 0.15]}
waves:
  solitary: {amplitude: 0.03, depth: 0.15, crest_x: 1.05}   # crest at 7 d
  absorbing:
    - {side: right, length: 1.2, beta: 2.0}   # [3.0, 4.2] m = [20 d, 28 d]; beta: thesis 3.28
ppe:
  alpha: 0.05
time:
  end: 1.4          # the crest passes G10 (x = 2.55 m) at about 1.13 s
  cfl: 0.1
output:
  interval: 0.05
  format: none
probes:
  - {name: G0, type: gauge, x: 1.05, datum: 0.15}
  - {name: G2, type: gauge, x: 1.35, datum: 0.15}
  - {name: G4, type: gauge, x: 1.65, datum: 0.15}
  - {name: G6, type: gauge, x: 1.95, datum: 0.15}
  - {name: G8, type: gauge, x: 2.25, datum: 0.15}
  - {name: G10, type: gauge, x: 2.55, datum: 0.15}
  - {name: G_ref, type: gauge, x: 2.85, datum: 0.15}   # 1 d before the zone: incident and reflected
