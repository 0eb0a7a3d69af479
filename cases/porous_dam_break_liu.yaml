# Porous dam break of Liu, Lin, Chang & Sakakiyama (1999) (issue 5): a water column released
# against a porous block of crushed rock; free-surface profiles at t = 0.35, 0.75, 1.15, 1.55,
# 1.95 s against the laboratory data (../shared/reference/liu1999_porous_dambreak_olaflow, via
# olaFlow's tutorial CR35_dambreak; python tools/validate_porous.py --liu).
# Set-up as olaFlow encodes it: tank 0.89 m x 0.58 m; block 0.30 <= x <= 0.59 m, full height,
# D50 = 15.9 mm, n = 0.49; the data's t = 0 profile (b1.dat) has the reservoir 0 < x < 0.2945 m
# filled to 0.35335 m and 0.0229 m of water downstream. Rounded here to whole particle rows
# (D0 = 5 mm): reservoir 0.295 m x 0.355 m, downstream layer 0.025 m (olaFlow's setFields value);
# a block edge between lattice rows put particles 0.6 D0 apart, shot off at 0.5 m/s.
# K_p and C_f are NOT calibrated: they follow from D50 and n by McDougal et al. (1993) and
# Arbhabhirama & Dinoy (1973), the thesis's laws (1.54e-7 m^2, 0.66); olaFlow used its own
# coefficients (a = 50, b = 2, calibrated by Jensen et al. 2014). D0 = 5 mm (our choice).
# Gauges every 2 cm (surface elevation above the floor, datum 0) give the profiles.
name: porous_dam_break_liu
description: Liu et al. (1999) dam break through a porous block; free-surface profiles vs the experiment.
particles:
  spacing: 0.005
geometry:
  tank: {length: 0.89, height: 0.58}
  fluid_blocks:
    - {name: reservoir, origin: [0.0, 0.0], size: [0.295, 0.355]}
    - {name: downstream, origin: [0.295, 0.0], size: [0.595, 0.025]}
# Storage porosity on (not in the thesis; docs/porous.md "Storage porosity"): the water front crosses a
# dry block, and a particle there must stand for its volume of pores, not of rock and pores.
porous:
  storage: true
  zones:
    - {name: rock, polygon: [[0.30, 0.0], [0.59, 0.0], [0.59, 0.58], [0.30, 0.58]], porosity: 0.49, d50: 0.0159}
ppe:
  alpha: 0.05
time:
  end: 2.0
output:
  interval: 0.05
  probe_every: 5
probes:
  - {name: G010, type: gauge, x: 0.01}
  - {name: G030, type: gauge, x: 0.03}
  - {name: G050, type: gauge, x: 0.05}
  - {name: G070, type: gauge, x: 0.07}
  - {name: G090, type: gauge, x: 0.09}
  - {name: G110, type: gauge, x: 0.11}
  - {name: G130, type: gauge, x: 0.13}
  - {name: G150, type: gauge, x: 0.15}
  - {name: G170, type: gauge, x: 0.17}
  - {name: G190, type: gauge, x: 0.19}
  - {name: G210, type: gauge, x: 0.21}
  - {name: G230, type: gauge, x: 0.23}
  - {name: G250, type: gauge, x: 0.25}
  - {name: G270, type: gauge, x: 0.27}
  - {name: G290, type: gauge, x: 0.29}
  - {name: G310, type: gauge, x: 0.31}
  - {name: G330, type: gauge, x: 0.33}
  - {name: G350, type: gauge, x: 0.35}
  - {name: G370, type: gauge, x: 0.37}
  - {name: G390, type: gauge, x: 0.39}
  - {name: G410, type: gauge, x: 0.41}
  - {name: G430, type: gauge, x: 0.43}
  - {name: G450, type: gauge, x: 0.45}
  - {name: G470, type: gauge, x: 0.47}
  - {name: G490, type: gauge, x: 0.49}
  - {name: G510, type: gauge, x: 0.51}
  - {name: G530, type: gauge, x: 0.53}
  - {name: G550, type: gauge, x: 0.55}
  - {name: G570, type: gauge, x: 0.57}
  - {name: G590, type: gauge, x: 0.59}
  - {name: G610, type: gauge, x: 0.61}
  - {name: G630, type: gauge, x: 0.63}
  - {name: G650, type: gauge, x: 0.65}
  - {name: G670, type: gauge, x: 0.67}
  - {name: G690, type: gauge, x: 0.69}
  - {name: G710, type: gauge, x: 0.71}
  - {name: G730, type: gauge, x: 0.73}
  - {name: G750, type: gauge, x: 0.75}
  - {name: G770, type: gauge, x: 0.77}
  - {name: G790, type: gauge, x: 0.79}
  - {name: G810, type: gauge, x: 0.81}
  - {name: G830, type: gauge, x: 0.83}
  - {name: G850, type: gauge, x: 0.85}
  - {name: G870, type: gauge, x: 0.87}
