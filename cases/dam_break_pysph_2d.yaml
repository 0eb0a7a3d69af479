# PySPH 1.0b2's dam_break_2d example geometry, for the side-by-side comparison
# (tools/compare_pysph.py): a 1 m wide x 2 m high column at the left of a 4 m x 4 m tank,
# dx = D0 = 0.02 m, h = 1.3 dx, to 1.0 s. PySPH puts particles on the lattice from 0 to 1 m
# inclusive (51 x 101 = 5151 fluid particles); ispher's lattice is offset by D0/2 from
# the walls (50 x 100 = 5000): 3 % fewer particles, stated wherever the two are compared.
name: dam_break_pysph_2d
description: PySPH dam_break_2d geometry (1 x 2 m column, 4 x 4 m tank), side-by-side benchmark
particles:
  spacing: 0.02
  smoothing_ratio: 1.3
geometry:
  tank: {length: 4.0, height: 4.0}
  fluid_blocks:
    - {name: column, origin: [0.0, 0.0], size: [1.0, 2.0]}
ppe:
  alpha: 0.05
time:
  end: 1.0
  cfl: 0.1
output:
  interval: 0.05
probes:
  - {name: right_wall, position: [4.0, 0.2]}
