# Tank at rest: verification of the hydrostatic pressure p = rho g (H - y).
# 0.4 m of water in a 0.4 m wide tank, D0 = 0.01 m (40 particles over the depth).
name: hydrostatic
description: Water at rest in a tank; pressure must equal rho g (H - y), particles must stay put.
particles:
  spacing: 0.01
geometry:
  tank: {length: 0.4, height: 0.6}
  fluid_blocks:
    - {name: water, origin: [0.0, 0.0], size: [0.4, 0.4]}
ppe:
  alpha: 0.05
time:
  end: 1.0
  cfl: 0.1
output:
  interval: 0.05
probes:
  - {name: bottom, position: [0.2, 0.0]}       # floor centre: rho g H = 3924 Pa
  - {name: mid_depth, position: [0.0, 0.2]}    # left wall at mid-depth: 1962 Pa
