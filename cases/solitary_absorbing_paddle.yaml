# Reflection of a solitary wave by the absorbing zone (issue 4), the wave made by Goring's paddle.
# As cases/solitary_absorbing.yaml (A/d = 0.2 on d = 0.15 m, D0 = 0.015 m = d/10, a 20 d sponge,
# sigma_max = 5 /s, G_ref 8 d before the zone), but the wave comes from the paddle of
# cases/solitary_paddle.yaml instead of the stacked start, whose staircase leaves trailing waves and
# surface noise of about +-D0/3 at G_ref (the stacked case's noise floor, about 6 %, is above the 5 % goal).
# Chosen here: the paddle 0.1 m from the left wall; G_ref 10 d from it (the paddle's wave is formed by
# 5 d: cases/solitary_paddle_travel.yaml); the zone [2.8, 5.8] m; the incident crest passes G_ref at about
# 2.24 s, so the record runs to 10.4 s to hold the end wall's echo as the stacked case's 9 s does.
name: solitary_absorbing_paddle
description: Goring paddle solitary wave A/d = 0.2 running into an absorbing zone; gauge 8 d before it.
particles:
  spacing: 0.015
geometry:
  tank: {length: 5.8, height: 0.3}
  walls:
    - {name: paddle, points: [[0.1, 0.3], [0.1, 0.0]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: still_water, origin: [0.1, 0.0], size: [5.7, 0.15]}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.03, depth: 0.15, start_ratio: 0.002}
  absorbing:
    - {side: right, length: 3.0, form: sponge, sigma_max: 5.0}   # power 2 (default)
ppe:
  alpha: 0.05
time:
  end: 10.4
output:
  format: none
probes:
  - {name: G_ref, type: gauge, x: 1.6, datum: 0.15}
  - {name: G_zone, type: gauge, x: 2.8, datum: 0.15}   # the zone's start line
