# DualSPHysics 5.4's CaseDambreakVal2D scene as issue 3 states it, for the time-to-solution
# comparison with the weakly compressible C++ peer: a 1 m wide x 2 m high water column at
# the left of a 4 m long, 3 m high tank, dp = D0 = 0.01 m (20 000 fluid particles), 1.0 s.
# DualSPHysics runs it at dt ~ 3.2e-5 s (sound-speed limited); ispher at Courant 0.1.
# CHOSEN: probe positions (not part of the comparison): the right wall 0.16 m above the floor.
# Spray thrown over the 3 m walls leaves the flow (guards.escaped: remove), as DualSPHysics
# excludes particles that leave its domain; without it the run stops at 0.945 s (left_domain,
# one particle over the right wall at y = 3.36 m; measured 2026-12-15).
name: dam_break_dsph_val2d
description: DualSPHysics CaseDambreakVal2D geometry (1 x 2 m column, 4 x 3 m tank), time-to-solution benchmark
particles:
  spacing: 0.01
  smoothing_ratio: 1.3
geometry:
  tank: {length: 4.0, height: 3.0}
  fluid_blocks:
    - {name: column, origin: [0.0, 0.0], size: [1.0, 2.0]}
ppe:
  alpha: 0.05
time:
  end: 1.0
  cfl: 0.1
guards:
  escaped: remove
output:
  interval: 0.05
probes:
  - {name: right_wall, position: [4.0, 0.16]}
