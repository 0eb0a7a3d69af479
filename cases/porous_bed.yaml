# Solitary wave over a porous bed: Packwood & Peregrine (1980), thesis 6.5 (CASES.md §6; issue 5).
# Still water h0 = 0.4 m above a porous bed hp = 0.4 m (n = 0.39, d50 = 0.55 cm, so K_p = 1.02e-8 m^2
# and C_f = 0.51 by the thesis's laws); H_i = 0.11 m; D0 = 0.04 m.
# Wave height against distance: python tools/validate_porous.py --bed (Packwood & Peregrine: H/H_i =
# 0.695 at 36 m; thesis SPH 0.672). Pressure pairs 1 mm above and below the interface (y = 0.4 m)
# at x = 10, 15, 20 m.
# Chosen here (the thesis does not say, or says what cannot be): the tank is 1.2 m high (the thesis
# writes 0.52 m, less than the 0.8 m of water); the first 3 m, where the thesis has no bed, are an
# impermeable step 0.4 m high, so the wave is made over the still depth h0 that the theory uses;
# the wave is made by a Goring piston paddle (clean, +0.5 % in cases/solitary_paddle.yaml) starting
# at x = 0.2 m (its dummy layers behind it), not by the thesis's initial profile; the bed starts
# at x = 3 m, and x in the theory is the distance from there.
name: porous_bed
description: Solitary wave H/h0 = 0.275 over a 0.4 m porous bed (Packwood & Peregrine 1980; thesis 6.5).
particles:
  spacing: 0.04
geometry:
  walls:
    - {name: flume, points: [[0.0, 1.2], [0.0, 0.4], [3.0, 0.4], [3.0, 0.0], [46.0, 0.0], [46.0, 1.2]]}
    - {name: paddle, points: [[0.2, 1.2], [0.2, 0.4]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: over_step, origin: [0.2, 0.4], size: [2.8, 0.4]}
    - {name: over_bed, origin: [3.0, 0.0], size: [43.0, 0.8]}   # the water in the bed's pores too
porous:
  zones:
    - {name: bed, polygon: [[3.0, 0.0], [46.0, 0.0], [46.0, 0.4], [3.0, 0.4]], porosity: 0.39, d50: 0.0055}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.11, depth: 0.4}
ppe:
  alpha: 0.05
time:
  end: 19.5         # the crest passes x = 39 m (36 m over the bed) at about 19 s
output:
  interval: 0.5
  probe_every: 2
probes:
  - {name: G3.5, type: gauge, x: 3.5, datum: 0.8}
  - {name: G4, type: gauge, x: 4, datum: 0.8}
  - {name: G5, type: gauge, x: 5, datum: 0.8}
  - {name: G6, type: gauge, x: 6, datum: 0.8}
  - {name: G7, type: gauge, x: 7, datum: 0.8}
  - {name: G8, type: gauge, x: 8, datum: 0.8}
  - {name: G9, type: gauge, x: 9, datum: 0.8}
  - {name: G10, type: gauge, x: 10, datum: 0.8}
  - {name: G11, type: gauge, x: 11, datum: 0.8}
  - {name: G12, type: gauge, x: 12, datum: 0.8}
  - {name: G13, type: gauge, x: 13, datum: 0.8}
  - {name: G14, type: gauge, x: 14, datum: 0.8}
  - {name: G15, type: gauge, x: 15, datum: 0.8}
  - {name: G16, type: gauge, x: 16, datum: 0.8}
  - {name: G17, type: gauge, x: 17, datum: 0.8}
  - {name: G18, type: gauge, x: 18, datum: 0.8}
  - {name: G19, type: gauge, x: 19, datum: 0.8}
  - {name: G20, type: gauge, x: 20, datum: 0.8}
  - {name: G21, type: gauge, x: 21, datum: 0.8}
  - {name: G22, type: gauge, x: 22, datum: 0.8}
  - {name: G23, type: gauge, x: 23, datum: 0.8}
  - {name: G24, type: gauge, x: 24, datum: 0.8}
  - {name: G25, type: gauge, x: 25, datum: 0.8}
  - {name: G26, type: gauge, x: 26, datum: 0.8}
  - {name: G27, type: gauge, x: 27, datum: 0.8}
  - {name: G28, type: gauge, x: 28, datum: 0.8}
  - {name: G29, type: gauge, x: 29, datum: 0.8}
  - {name: G30, type: gauge, x: 30, datum: 0.8}
  - {name: G31, type: gauge, x: 31, datum: 0.8}
  - {name: G32, type: gauge, x: 32, datum: 0.8}
  - {name: G33, type: gauge, x: 33, datum: 0.8}
  - {name: G34, type: gauge, x: 34, datum: 0.8}
  - {name: G35, type: gauge, x: 35, datum: 0.8}
  - {name: G36, type: gauge, x: 36, datum: 0.8}
  - {name: G37, type: gauge, x: 37, datum: 0.8}
  - {name: G38, type: gauge, x: 38, datum: 0.8}
  - {name: G39, type: gauge, x: 39, datum: 0.8}
  - {name: G40, type: gauge, x: 40, datum: 0.8}
  - {name: G41, type: gauge, x: 41, datum: 0.8}
  - {name: P10_above, type: fluid_pressure, position: [10.0, 0.401]}
  - {name: P10_below, type: fluid_pressure, position: [10.0, 0.399]}
  - {name: P15_above, type: fluid_pressure, position: [15.0, 0.401]}
  - {name: P15_below, type: fluid_pressure, position: [15.0, 0.399]}
  - {name: P20_above, type: fluid_pressure, position: [20.0, 0.401]}
  - {name: P20_below, type: fluid_pressure, position: [20.0, 0.399]}
