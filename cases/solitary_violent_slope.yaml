# Violent solitary wave H/d = 0.6 breaking on a 1:10 slope (issue 7, "stability at the
# extremes"; docs/stability.md). Not a validation case: it is meant to find where the method
# fails (tools/stability_map.py, tests/test_stability.py), so it is small and coarse.
# Every dimension is chosen here (no experiment is reproduced):
# - d = 0.1 m of still water, D0 = 0.01 m: 10 particles over the depth (the issue's coarse
#   resolution), about 1 900 fluid particles, a run to 3 s takes a minute or two at C = 0.1.
# - H = 0.06 m: H/d = 0.6, the largest amplitude the schema accepts (first-order solitary
#   theory; the wave breaks near 0.78). The initial profile generator (waves.solitary) is
#   used, as in cases/solitary_runup.yaml; the Goring paddle (cases/solitary_paddle.yaml)
#   accepts 0.6 too but needs a stroke of sqrt(16 H d / 3) = 0.18 m and a longer flume.
# - k = sqrt(3 H / (4 d^3)) = 6.7 1/m; the crest starts at x = 0.6 m (k x = 4.0: eta there,
#   at the offshore wall, is 0.13 % of H) and the toe of the slope is 0.7 m further on
#   (x = 1.3 m, eta/H = 0.04 % at t = 0), so the whole wave starts over the flat bed.
# - The 1:10 slope runs from the toe (x = 1.3 m) through the still-water shoreline
#   (x = 2.3 m) up to x = 5.3 m, 0.3 m = 3 d above the still water: the non-breaking run-up
#   law of Synolakis (1987), R/d = 2.831 sqrt(cot beta) (H/d)^(5/4) = 4.7, overestimates a
#   breaking wave, which runs up 1-2 d; 3 d leaves room and the wall costs only its particles.
# - The offshore wall is 0.4 m tall (4 d; the reflected wave stays far below it).
# - The wave travels at c = sqrt(g (d + H)) = 1.25 m/s: it reaches the toe at about 0.55 s,
#   breaks over the slope and runs up from about 1.4 s; end at 3 s (the run-up has peaked
#   and is running down).
# - alpha = 0.05 (the thesis's mixed source term of the dam break); C = 0.1 (the default).
name: solitary_violent_slope
description: Violent solitary wave H/d = 0.6 breaking on a 1:10 slope, d = 0.1 m, 10 particles over the depth.
particles:
  spacing: 0.01
geometry:
  walls:
    - {name: beach, points: [[0.0, 0.4], [0.0, 0.0], [1.3, 0.0], [5.3, 0.4]]}
  fluid_blocks:
    - {name: sea, origin: [0.0, 0.0], size: [2.3, 0.1]}   # the part under the slope is dropped
waves:
  solitary: {amplitude: 0.06, depth: 0.1, crest_x: 0.6}
ppe:
  alpha: 0.05
time:
  end: 3.0
  cfl: 0.1
output:
  interval: 0.05
  format: none
probes:
  - {name: R, type: runup, wall: beach, datum: 0.1}   # highest wet point above the still water
  - {name: G_toe, type: gauge, x: 1.3, datum: 0.1}    # surface elevation eta at the toe
  - {name: G_mid, type: gauge, x: 1.8, datum: 0.1}    # halfway up to the shoreline (depth 0.05 m)
