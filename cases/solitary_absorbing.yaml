# Reflection of a solitary wave by the absorbing zone (issue 4; thesis 3.27-3.28).
# The wave of cases/solitary_flat.yaml (A/d = 0.2, d = 0.15 m) at D0 = 0.015 m (d/10) in a
# longer channel, so that the gauge G_ref sees the incident and the reflected wave apart:
# chosen here: crest at 7 d, G_ref at 15 d, absorbing zone [23 d, 33 d] (10 d long; the
# wave is about 15 d long between its 1 % points); the reflection from the zone's start
# returns to G_ref about 16 d / c = 1.8 s after the incident crest.
name: solitary_absorbing
description: Solitary wave A/d = 0.2 running into an absorbing zone; gauge 8 d before it.
particles:
  spacing: 0.015
geometry:
  tank: {length: 4.95, height: 0.3}
  fluid_blocks:
    - {name: still_water, origin: [0.0, 0.0], size: [4.95, 0.15]}
waves:
  solitary: {amplitude: 0.03, depth: 0.15, crest_x: 1.05}
  absorbing:
    - {side: right, length: 1.5, beta: 2.0}   # thesis 3.28: f applied every step
ppe:
  alpha: 0.05
time:
  end: 4.0
output:
  format: none
probes:
  - {name: G_ref, type: gauge, x: 2.25, datum: 0.15}
  - {name: G_zone, type: gauge, x: 3.45, datum: 0.15}   # the zone's start line
