# Control for cases/porous_bed.yaml: the same tank, paddle, wave, resolution, time step and gauges,
# with an impermeable floor at y = 0.4 m where the porous bed's top was (no bed, no porous zone).
# The numerical wave changes height on its way over a solid floor too (at D0 = h0/10 it grows);
# python tools/validate_porous.py --bed --control DIR divides the bed's crest heights by this
# run's, gauge by gauge, to separate the bed's attenuation from the numerics' growth.
name: porous_bed_control
description: Control of porous_bed - the same solitary wave H/h0 = 0.275 over a solid floor.
particles:
  spacing: 0.04
geometry:
  walls:
    - {name: flume, points: [[0.0, 1.2], [0.0, 0.4], [46.0, 0.4], [46.0, 1.2]]}
    - {name: paddle, points: [[0.2, 1.2], [0.2, 0.4]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: over_step, origin: [0.2, 0.4], size: [2.8, 0.4]}
    - {name: over_bed, origin: [3.0, 0.4], size: [43.0, 0.4]}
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
