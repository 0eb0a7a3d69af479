# The Goring paddle's solitary wave (cases/solitary_paddle.yaml) over 10 d of travel (issue 4: the
# crest height loss after travelling 10 d, on a clean wave; the stacked start of
# cases/solitary_flat.yaml "breathes" by +-10 % of A and is not one).
# Target A = 0.03 m on d = 0.15 m (A/d = 0.2), D0 = 0.01 m, paddle as in solitary_paddle.yaml.
# Chosen here: gauges 2, 5, 10 and 15 d from the paddle's initial position (the loss is G15d over G5d,
# 10 d of travel); the flume is 4.0 m long so that the end wall's reflection, whose front leaves the
# wall when the wave's 1 % point (7.5 d ahead of the crest) arrives, reaches G15d only after the
# crest has passed it (1.65 m from the wall, more than the 0.56 m needed).
name: solitary_paddle_travel
description: Goring paddle solitary wave A/d = 0.2 over 10 d of travel; gauges 2, 5, 10 and 15 d from the paddle.
particles:
  spacing: 0.01
geometry:
  tank: {length: 4.0, height: 0.3}
  walls:
    - {name: paddle, points: [[0.1, 0.3], [0.1, 0.0]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: still_water, origin: [0.1, 0.0], size: [3.9, 0.15]}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.03, depth: 0.15, start_ratio: 0.002}
ppe:
  alpha: 0.05
time:
  end: 3.1          # the crest passes G15d at about 2.8 s
output:
  interval: 0.05
  format: none
probes:
  - {name: G2d, type: gauge, x: 0.4, datum: 0.15}
  - {name: G5d, type: gauge, x: 0.85, datum: 0.15}
  - {name: G10d, type: gauge, x: 1.6, datum: 0.15}
  - {name: G15d, type: gauge, x: 2.35, datum: 0.15}
  - {name: F_paddle, type: force, wall: paddle}
