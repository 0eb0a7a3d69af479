# Solitary wave over a submerged porous breakwater: Wu & Hsiao (2013), thesis 6.6 (CASES.md §7; issue 5).
# Still depth d = 0.106 m, H/d = 0.45 (H = 0.0477 m); breakwater 0.13 m long x 0.065 m high on the
# floor, d50 = 1.5 cm, n = 0.52 (K_p and C_f from d50 and n by the thesis's laws: 1.90e-7 m^2, 0.81);
# weather side at x = 4 m (x = 0 of the thesis's coordinates); tank 8 m long, 0.2 m high; absorbing
# zone at the right end; no-slip bottom; D0 = 0.005 m; 8 s.
# Gauges WG1 and WG2 at 1.8 m before and after the weather side; particle snapshots every 0.05 s
# include the velocity fields at t = 1.45, 1.65, 1.85, 2.05, 2.25 s for ParaView.
# Chosen here: the wave is made by a Goring piston paddle starting at x = 0.03 m (the thesis tuned
# its incident height so that WG1 matched the experiment; we use the nominal H and do not tune);
# the absorbing zone is a 2 m (19 d) sponge, as cases/solitary_absorbing.yaml (which reflects 14 %
# of a solitary wave, against 65 % for the thesis form's zone); t = 0 is the paddle's start,
# so the snapshot times are not the thesis's (its t = 0 is not stated in a form we could match).
name: submerged_breakwater
description: Solitary wave H/d = 0.45 over a submerged porous breakwater (Wu & Hsiao 2013; thesis 6.6).
particles:
  spacing: 0.005
geometry:
  tank: {length: 8.0, height: 0.2}
  walls:
    - {name: paddle, points: [[0.03, 0.2], [0.03, 0.0]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: still_water, origin: [0.03, 0.0], size: [7.97, 0.106]}
porous:
  zones:
    - {name: breakwater, polygon: [[4.0, 0.0], [4.13, 0.0], [4.13, 0.065], [4.0, 0.065]], porosity: 0.52, d50: 0.015}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.0477, depth: 0.106}
  absorbing:
    - {side: right, length: 2.0, form: sponge, sigma_max: 5.0, power: 2}
ppe:
  alpha: 0.05
time:
  end: 8.0
output:
  interval: 0.05
  probe_every: 2
probes:
  - {name: WG1, type: gauge, x: 2.2, datum: 0.106}
  - {name: WG2, type: gauge, x: 5.8, datum: 0.106}
  - {name: P_front, type: fluid_pressure, position: [3.999, 0.03]}   # pressure pair across the weather face
  - {name: P_front_in, type: fluid_pressure, position: [4.001, 0.03]}
