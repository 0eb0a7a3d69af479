# Solitary wave run-up on a 1:20 beach without the house (thesis 4.3; CASES.md §4): the
# beach, wave and resolution of cases/solitary_runup_house.yaml (see its comments for the
# dimensions chosen); probe R is the run-up, the thesis quotes R = 2.52 m (RANS).
name: solitary_runup
description: Solitary wave H/d = 0.4 running up a 1:20 beach, no house (thesis 4.3, R = 2.52 m by RANS).
particles:
  spacing: 0.2
geometry:
  walls:
    - {name: beach, points: [[0.0, 10.0], [0.0, 0.0], [71.0, 0.0], [241.0, 8.5]]}
  fluid_blocks:
    - {name: sea, origin: [0.0, 0.0], size: [171.0, 5.0]}   # the part under the beach is dropped
waves:
  solitary: {amplitude: 2.0, depth: 5.0, crest_x: 21.0}
ppe:
  alpha: 0.55
time:
  # the run-up peaks at 36 s (R = 2.79 m, session 7) and is still rising at 25 s (2.09 m)
  end: 37.0
# Splash thrown out of the domain (above guards.domain_top or past the walls) leaves the flow
# instead of stopping the run (guards.escaped: remove; counted in summary.json as particles_removed):
# before the spray rule, the full run stopped at 19.13 s on a particle thrown to y = 22 m during the run-up.
guards:
  escaped: remove
output:
  interval: 0.5
probes:
  - {name: R, type: runup, wall: beach, datum: 5.0}   # highest wet point above the still water
  - {name: G_offshore, type: gauge, x: 41.0, datum: 5.0}   # 130 m from the shoreline
  - {name: G_toe, type: gauge, x: 71.0, datum: 5.0}        # toe of the beach
