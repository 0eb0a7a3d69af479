# Solitary wave made by a piston paddle moved by Goring's law (issue 4; thesis 3.25, Goring 1978).
# Target A = 0.03 m on d = 0.15 m (A/d = 0.2), D0 = 0.01 m, as cases/solitary_flat.yaml.
# Chosen here: the paddle starts 0.1 m from the left tank wall (its stroke sqrt(16 A d / 3)
# is 0.155 m, it moves towards +x, and the dry strip behind it holds its dummy layers);
# the gauge G5d stands 5 d = 0.75 m from the paddle's initial position; the flume is
# 2.5 m long, so the reflection from the end wall reaches G5d only after the run ends.
name: solitary_paddle
description: Goring piston paddle making a solitary wave A/d = 0.2; gauges 2 d and 5 d from the paddle.
particles:
  spacing: 0.01
geometry:
  tank: {length: 2.5, height: 0.3}
  walls:
    - {name: paddle, points: [[0.1, 0.3], [0.1, 0.0]]}   # fluid on its right (+x)
  fluid_blocks:
    - {name: still_water, origin: [0.1, 0.0], size: [2.4, 0.15]}
waves:
  paddle:
    wall: paddle
    goring: {amplitude: 0.03, depth: 0.15, start_ratio: 0.002}
ppe:
  alpha: 0.05
time:
  end: 2.2          # the crest passes G5d at about 1.7 s
output:
  interval: 0.05
  format: none
probes:
  - {name: G2d, type: gauge, x: 0.4, datum: 0.15}
  - {name: G5d, type: gauge, x: 0.85, datum: 0.15}
  - {name: F_paddle, type: force, wall: paddle}
