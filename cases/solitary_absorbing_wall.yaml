# Reflection of a solitary wave by an active absorbing wall (issue 4): the wave of
# cases/solitary_absorbing_paddle.yaml (Goring's paddle, A/d = 0.2 on d = 0.15 m, D0 = 0.015 m = d/10,
# G_ref 10 d from the paddle), but the flume ends 8 d after G_ref in a piston moved by the elevation
# measured in front of it (ispher/waves/absorber.py; Schaeffer & Klopman 2000, Altomare et al. 2017),
# instead of in a 20 d sponge. Not in the thesis, whose only absorber is the damping zone (3.27-3.28).
# Chosen here: the absorbing wall at x = 2.8 m (where the sponge of the paddle case starts), 0.6 m of dry
# tank behind it for its stroke and dummy layers (a solitary wave pushes it back by its volume over the
# depth, 2A/(kd) = 0.155 m); the record runs to 10.4 s like the sponge case's, so that whatever the wall
# sends back, and any drift of it, passes G_ref (the wall's first echo could be there from about 4 s).
name: solitary_absorbing_wall
description: Goring paddle solitary wave A/d = 0.2 running into an active absorbing wall 8 d after the gauge.
particles:
  spacing: 0.015
geometry:
  tank: {length: 3.4, height: 0.3}
  walls:
    - {name: paddle, points: [[0.1, 0.3], [0.1, 0.0]]}      # fluid on its right (+x)
    - {name: absorber, points: [[2.8, 0.0], [2.8, 0.3]]}    # fluid on its left (-x)
  fluid_blocks:
    - {name: still_water, origin: [0.1, 0.0], size: [2.7, 0.15]}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.03, depth: 0.15, start_ratio: 0.002}
  absorber:
    wall: absorber
    depth: 0.15
    law: mass_flux
    stroke: 0.45
ppe:
  alpha: 0.05
time:
  end: 10.4
output:
  format: none
probes:
  - {name: G_ref, type: gauge, x: 1.6, datum: 0.15}
  - {name: G_wall, type: gauge, x: 2.7, datum: 0.15}   # 0.1 m before the absorbing wall's start
