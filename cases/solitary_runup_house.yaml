# Solitary wave run-up on a 1:20 beach and its impact on a beach house (thesis 4.3;
# Xiao & Huang 2008; CASES.md §4). d = 5 m, H = 2 m, D0 = 0.2 m, alpha = 0.55.
# Reading of the thesis's domain ("171 m offshore of the initial shoreline"): 71 m of flat
# bed from the offshore wall (x = 0) to the toe of the beach (x = 71 m), then 100 m of
# 1:20 slope up to the initial shoreline (x = 171 m, y = 5 m). Chosen here: the beach goes
# on at 1:20 to x = 241 m (3.5 m above the still water, R = 2.52 m reaches x = 221.4 m);
# the offshore wall is 10 m high; the crest starts 150 m from the shoreline (x = 21 m).
# House (chosen, the thesis gives no size): 10 m wide, 6 m tall, placed by the elevation of
# its weather-side toe above the still-water level, geometry.structures.0.elevation:
#   h = -R/4, 0, R/4, R/2, 3R/4  ->  --set geometry.structures.0.elevation=-0.63 | 0 | 0.63 | 1.26 | 1.89
# Force on its weather face normalised F/(rho g d^2) (probe F_house); the thesis's time
# (t - t0)/sqrt(d/g) has t0 = 0 here (the crest starts 150 m from the shoreline).
# No-house variant: cases/solitary_runup.yaml (same beach, run-up probe).
# Cost (estimate): about 15 600 fluid particles, 2.9e-3 s steps, ~9 000 steps to 25 s.
name: solitary_runup_house
description: Solitary wave H/d = 0.4 on a 1:20 beach hitting a house at a chosen elevation (thesis 4.3).
particles:
  spacing: 0.2
geometry:
  walls:
    - {name: beach, points: [[0.0, 10.0], [0.0, 0.0], [71.0, 0.0], [241.0, 8.5]]}
  structures:
    - {name: house, ground: beach, elevation: 0.0, datum: 5.0, width: 10.0, height: 6.0}
  fluid_blocks:
    - {name: sea, origin: [0.0, 0.0], size: [171.0, 5.0]}   # the part under the beach is dropped
waves:
  solitary: {amplitude: 2.0, depth: 5.0, crest_x: 21.0}
ppe:
  alpha: 0.55
time:
  end: 25.0
# Splash thrown out of the domain (above guards.domain_top or past the walls) leaves the flow
# instead of stopping the run (guards.escaped: remove; counted in summary.json as particles_removed):
# before the spray rule the h = -R/4 run was made with guards.domain_top = 60, and its splash reached 23 m/s.
guards:
  escaped: remove
output:
  interval: 0.5
probes:
  - {name: F_house, type: force, wall: house, segments: [0, 0], normalise: rho_g_d2, depth: 5.0}
  - {name: G_offshore, type: gauge, x: 41.0, datum: 5.0}   # 130 m from the shoreline
  - {name: G_toe, type: gauge, x: 71.0, datum: 5.0}        # toe of the beach
